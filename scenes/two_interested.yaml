# Two people who both want to interact: attention on one at a time, without flipping.
name: two people both interested
description: Two people stand side by side at 2 m and face the robot.
duration_s: 16
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo, shirt: [0.2, 0.5, 0.3]}
    start_m: [2.0, 0.35]
    script:
      - {at_s: 0, do: face_robot}
    intent: [[0.5, 16]]
  - id: 2
    character: {face: procedural, face_seed: 12, height_m: 1.68, shirt: [0.2, 0.3, 0.6]}
    start_m: [2.1, -0.4]
    script:
      - {at_s: 0, do: face_robot}
    intent: [[0.5, 16]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  # Person 2 used to wear a shirt the skin classifier accepts on every torso pixel, which pulled
  # their head state onto the chest and lost them (the seed profile's F1 median 0.12); with a
  # blue shirt the scene tests two interested people, and the skin-coloured shirt is its own
  # scenario (skin_clothing.yaml). heed profile: F1 0.96 on seeds 1 and 2.
  - {metric: interest.f1, op: ">=", value: 0.9}
  - {metric: interest.attention_switches, op: "<=", value: 1}
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
