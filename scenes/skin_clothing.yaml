# A person in a skin-coloured shirt (the skin classifier accepts every torso pixel) faces the
# robot: the head state must stay on the head, not slide down onto the chest (tracker/README.md,
# head_shape_score). The seed's maxRect counts pixels, so its head box settles on the shirt.
name: skin-coloured clothing
description: A person in a skin-coloured shirt walks up to 2 m and faces the robot.
duration_s: 14
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo, shirt: [0.6, 0.5, 0.2]}
    start_m: [3.5, -0.6]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, -0.1], speed_m_s: 0.7}
      - {at_s: 3, do: face_robot}
    intent: [[3.5, 14]]
# Thresholds: what the heed profile achieves (seeds 1 and 2: 3D IDF1 0.88 and 0.81, interest F1
# 0.98 and 1.0; the seed profile: 0.40 and 0.54, F1 0).
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.75}
  - {metric: interest.f1, op: ">=", value: 0.9}
