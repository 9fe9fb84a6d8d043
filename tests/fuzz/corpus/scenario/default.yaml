# The default scenario (the README's main command): one person walks up to the robot, stops at
# 1.8 m, faces it and wants to interact; later looks away and leaves.
name: one person approaches
description: A visitor walks in, faces the robot for 8 s, looks away and leaves.
duration_s: 20
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
mode: full
room: {size_m: [8, 6, 2.8], floor: carpet, walls: plaster}
people:
  - id: 1
    character: {height_m: 1.75, face: photo}
    start_m: [4.5, 1.2]
    script:
      - {at_s: 0, do: walk_to, target_m: [1.8, 0.1], speed_m_s: 0.8}
      - {at_s: 4, do: face_robot}
      - {at_s: 13, do: look_away, yaw_deg: 70}
      - {at_s: 15, do: leave, target_m: [3, -2.8], speed_m_s: 1.0}
    intent: [[4.5, 13]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
  - {metric: interest.precision, op: ">=", value: 0.8}
  - {metric: interest.f1, op: ">=", value: 0.6}
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.5}
