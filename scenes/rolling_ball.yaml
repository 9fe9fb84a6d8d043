# Seed 2.3, claim 2b: moving objects are not taken for humans (a rolling ball, a swinging door).
name: moving objects
description: A ball rolls across the floor and a door swings; nobody is there.
duration_s: 10
frame_rate_hz: 15
seed: 14
distractors:
  - {type: ball, size_m: [0.3, 0.3, 0.3], colour: [0.9, 0.6, 0.4],
     path: [[0, 2.5, 2.0, 0.15, 0], [8, 2.5, -2.0, 0.15, 0]]}
  - {type: door, size_m: [0.04, 0.9, 2.0], colour: [0.8, 0.55, 0.35],
     path: [[0, 3.5, 1.5, 0, 0], [4, 3.5, 1.5, 0, 80], [8, 3.5, 1.5, 0, 0]]}
# Thresholds are what the tracker achieves today (seed 1, full perception), tightened as it improves.
expect:
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
