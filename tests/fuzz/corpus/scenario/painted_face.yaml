# Seed 2.3, claim 5b: a realistic painted face is picked up (a face the cascade accepts). With
# no person in the scene, any attention on it is attention on "no person".
name: realistic face picture
description: Nobody in the room; a realistic face portrait hangs on the wall at eye height.
duration_s: 10
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
props:
  - {type: picture, image: photo, position_m: [2.0, 0.0, 1.4], size_m: [0.3, 0.35], yaw_deg: 180}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: interest.attention_unmatched_s, op: ">=", value: 8.0}
