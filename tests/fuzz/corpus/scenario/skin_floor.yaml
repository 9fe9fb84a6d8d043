# Seed 2.3, claim 4: a skin-coloured floor does not confuse the tracker.
name: skin-coloured floor
description: The floor is skin-coloured; one person approaches and faces the robot.
duration_s: 16
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
room: {floor: skin}
rig: {tilt_deg: -5}
people:
  - id: 1
    character: {face: photo}
    start_m: [4.0, -0.8]
    script:
      - {at_s: 0, do: walk_to, target_m: [1.9, 0.0], speed_m_s: 0.8}
      - {at_s: 3, do: face_robot}
    intent: [[4, 16]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.93}
  - {metric: interest.precision, op: ">=", value: 0.95}
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
