#!/usr/bin/env python3
"""suite_table.py BASE NEW [SCENE...]: the five-seed medians of every scene, BASE -> NEW.

BASE and NEW each hold NAME/seed_N/metrics.json: the folder `ctest -R '^scenario\\.'` writes
(build/scenario-out) or the parent of `heed run --out` folders (tools/suite_profiles.sh).
Prints the table of tracker/README.md ("The seed and heed profiles over the whole suite, five
seeds"): per scene the runs found, the runs meeting every expectation, and the medians over the
seeds (a cell shows one figure when both round alike); then the medians of the scene medians over
the scenes with a person to track, and the means over all runs."""
import json
import os
import statistics
import sys

COLS = [("MOTA", "tracking.clear.mota"), ("IDF1", "tracking.identity.idf1"),
        ("HOTA", "tracking.hota.hota"), ("3DIDF1", "tracking_3d.identity.idf1"),
        ("F1", "interest.f1"), ("prec", "interest.precision"),
        ("lat", "interest.median_latency_s"), ("noint", "interest.attention_without_intent_s"),
        ("cent", "centring.followed_centred_fraction"), ("grp", "centring.group_framed_fraction")]
SUMMARY = ["MOTA", "IDF1", "HOTA", "3DIDF1", "F1"]


def get(d, path):
    for k in path.split("."):
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d if isinstance(d, (int, float)) and not isinstance(d, bool) else None


def load(root, scene):
    out = {}
    d = os.path.join(root, scene)
    if not os.path.isdir(d):
        return out
    for s in sorted(os.listdir(d)):
        f = os.path.join(d, s, "metrics.json")
        if s.startswith("seed_") and os.path.isfile(f):
            with open(f) as fh:
                out[s] = json.load(fh)
    return out


def med(runs, path):
    v = [get(m, path) for m in runs.values()]
    v = [x for x in v if x is not None]
    return statistics.median(v) if v else None


def fmt(x):
    return "-" if x is None else f"{x:.2f}"


def pair(x, y, digits=2):
    a, b = (f"{v:.{digits}f}" if v is not None else "-" for v in (x, y))
    return a if a == b else f"{a} → {b}"


def main():
    base, new = sys.argv[1], sys.argv[2]
    scenes = sys.argv[3:] or sorted(
        s for s in set(os.listdir(base)) | set(os.listdir(new))
        if os.path.isdir(os.path.join(base, s)) or os.path.isdir(os.path.join(new, s)))
    print("| scene | n | pass | " + " | ".join(c for c, _ in COLS) + " |")
    print("|---" * (len(COLS) + 3) + "|")
    runs = {"a": [], "b": []}
    passed = {"a": 0, "b": 0}
    scene_meds = {"a": {c: [] for c in SUMMARY}, "b": {c: [] for c in SUMMARY}}
    for sc in scenes:
        a, b = load(base, sc), load(new, sc)
        if not a and not b:
            continue
        pa = sum(1 for m in a.values() if m.get("pass"))
        pb = sum(1 for m in b.values() if m.get("pass"))
        passed["a"] += pa
        passed["b"] += pb
        runs["a"] += a.values()
        runs["b"] += b.values()
        cells = [pair(med(a, p), med(b, p)) for _, p in COLS]
        print(f"| {sc} | {len(a)}/{len(b)} | {pa} → {pb} | " + " | ".join(cells) + " |")
        # A scene with a person to track: a ground-truth person scored (MOTA not exactly 0).
        tracked = any((get(m, "tracking.clear.mota") or 0.0) != 0.0 for m in (*a.values(), *b.values()))
        if tracked:
            for key, r in (("a", a), ("b", b)):
                for c, p in COLS:
                    if c in SUMMARY and med(r, p) is not None:
                        scene_meds[key][c].append(med(r, p))
    print()
    print(f"runs meeting their expectations: {passed['a']} of {len(runs['a'])} → "
          f"{passed['b']} of {len(runs['b'])}")
    print("medians of the scene medians over the scenes with a person to track (" +
          f"{len(scene_meds['b']['MOTA'])}): " + ", ".join(
              f"{c} {pair(statistics.median(scene_meds['a'][c]) if scene_meds['a'][c] else None, statistics.median(scene_meds['b'][c]) if scene_meds['b'][c] else None)}"
              for c in SUMMARY))
    print("means over all runs: " + ", ".join(
        f"{c} {pair(statistics.mean([get(m, p) for m in runs['a'] if get(m, p) is not None] or [0]), statistics.mean([get(m, p) for m in runs['b'] if get(m, p) is not None] or [0]), 3)}"
        for c, p in COLS if c in SUMMARY))


if __name__ == "__main__":
    main()
