# Seed 2.3, claim 5a: a cartoon face on a sheet of paper is not taken for a face.
name: cartoon face poster
description: Nobody in the room; a cartoon face hangs on the far wall at eye height.
duration_s: 10
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
props:
  - {type: picture, image: cartoon, position_m: [2.2, 0.0, 1.4], size_m: [0.3, 0.3], yaw_deg: 180}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
  # The poster was wholly in view at least 3 s of the 10 (the heed profile's search looks
  # elsewhere part of the time: 4.1 s; the seed profile never turns: 10 s).
  - {metric: pictures.in_view_s, op: ">=", value: 3.0}
