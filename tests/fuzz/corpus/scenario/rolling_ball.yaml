# Seed 2.3, claim 2b: moving objects are not taken for humans (a rolling ball, a swinging door,
# a pet-sized object trotting across, all in skin-like colours). The rig stands low and looks
# down so that the floor in front of it is in view.
name: moving objects
description: A ball rolls across the floor, a door swings and a pet-sized box trots by; nobody is there.
duration_s: 10
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
rig: {height_m: 1.0, tilt_deg: -10}
distractors:
  - {type: ball, size_m: [0.3, 0.3, 0.3], colour: [0.9, 0.6, 0.4],
     path: [[0, 2.5, 1.0, 0.15, 0], [8, 2.5, -1.0, 0.15, 0]]}
  - {type: door, size_m: [0.04, 0.9, 2.0], colour: [0.8, 0.55, 0.35],
     path: [[0, 3.4, 0.3, 0, 0], [4, 3.4, 0.3, 0, 80], [8, 3.4, 0.3, 0, 0]]}
  - {type: box, size_m: [0.5, 0.22, 0.3], colour: [0.8, 0.58, 0.42],
     path: [[0, 2.9, -1.2, 0.15, 90], [6, 2.9, 1.2, 0.15, 90], [10, 2.9, 1.2, 0.15, 90]]}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
