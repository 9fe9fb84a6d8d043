# Darker skin in the room's normal light: Monk skin tone 9 of 10 (scenes/README.md, skin_tone).
# The seed's fixed skin bounds (V >= 89) reject most of such a face's pixels.
name: dark skin tone
description: A person with a dark skin tone (Monk 9) walks up to 2 m and faces the robot.
duration_s: 12
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {skin_tone: 9, face: photo, hair: short, hair_colour: [0.05, 0.04, 0.04], shirt: [0.7, 0.7, 0.75]}
    start_m: [3.2, -0.5]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, -0.1], speed_m_s: 0.8}
      - {at_s: 2, do: face_robot}
    intent: [[2.5, 12]]
# Thresholds: what the heed profile should meet. Without skin_face_model no head state ever forms
# on the face (3D IDF1 0 and interest F1 0 on every seed). With it alone the head formed at the
# first face detection on the face's depth, 3.0 s in (3D IDF1 0.86 on every seed); with
# skin_seed_at_every_depth and search_startup_cycle (tracker/README.md, "Dark skin and the child
# near the robot, measured") 0.99, 0.96, 0.74, 0.96, 0.99 (seed 3: a wrong-depth state in front
# of the face, then a far-wall patch under its id), interest F1 0.98-1.00.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
  - {metric: interest.f1, op: ">=", value: 0.9}
  - {metric: attended_after_s, person: 1, during_s: [2.5, 12], op: "<=", value: 1.5}
