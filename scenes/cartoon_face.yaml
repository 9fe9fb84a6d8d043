# Seed 2.3, claim 5a: a cartoon face on a sheet of paper is not taken for a face.
name: cartoon face poster
description: Nobody in the room; a cartoon face hangs on the far wall at eye height.
duration_s: 10
frame_rate_hz: 15
seed: 6
props:
  - {type: picture, image: cartoon, position_m: [2.2, 0.0, 1.4], size_m: [0.3, 0.3], yaw_deg: 180}
# Thresholds are what the tracker achieves today (seed 1, full perception), tightened as it improves.
expect:
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
