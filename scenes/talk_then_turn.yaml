# Two people talk face to face at 2.6 m, each in profile to the robot, the first in a
# skin-coloured shirt at the image's left edge; at 6 s the first turns to the robot and stays.
# A head in profile shows less skin than the neck and the shirt below it: before
# shape_below_crown (tracker/README.md) person 1's head state flipped between the head and
# 31-32 px below it every two to four frames, and at the turn a new state formed on the face
# (3D IDF1 0.69-0.72, 2D MOTA 0.80). The seed profile: MOTA -0.25, 3D IDF1 0.01, F1 0.03.
name: talk, then turn to the robot
description: Two talk facing each other; one turns to the robot and stays.
duration_s: 14
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo, shirt: [0.6, 0.3, 0.2]}
    start_m: [2.6, 0.5]
    script:
      - {at_s: 0, do: face_point, target_m: [2.6, -0.5]}
      - {at_s: 0.5, do: talk}
      - {at_s: 6, do: face_robot}
    intent: [[6.5, 14]]
  - id: 2
    character: {height_m: 1.66, face: procedural, face_seed: 9, hair: long, skin_tone: 6}
    start_m: [2.6, -0.5]
    script:
      - {at_s: 0, do: face_point, target_m: [2.6, 0.5]}
      - {at_s: 0.5, do: talk}
# Thresholds: what the heed profile achieves as the median over the five seeds (2D MOTA 0.98,
# 3D IDF1 0.99, HOTA 0.79, interest F1 0.97, no attention without intent), with a margin.
expect:
  - {metric: interest.f1, op: ">=", value: 0.9}
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.5}
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.95}
  - {metric: tracking.clear.mota, op: ">=", value: 0.9}
  - {metric: tracking.hota.hota, op: ">=", value: 0.7}
