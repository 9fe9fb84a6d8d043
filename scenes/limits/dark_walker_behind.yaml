# A known limit of the heed profile, kept out of the suite: two people walk in; person 1 stops at
# 2 m and faces the robot, person 2 (skin tone 8) walks past behind at 3.2 m, in profile.
# Measured (heed profile, five seeds, December 25): person 1 attended (interest F1 0.97), person 2
# hardly tracked (0.00-0.08 of their 1.7 s in view). The same walk with the default skin:
# tracked 0.38-0.77. A dark-skinned head in profile shows no face to learn a skin model from, and the
# fixed skin bounds reject it, so no head state forms. tracker/README.md, "Known limits,
# measured".
name: a dark-skinned walker behind an interested person
description: Two walk in; one stops and faces the robot, the other walks past behind.
duration_s: 14
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {height_m: 1.72, face: photo, shirt: [0.5, 0.5, 0.2]}
    start_m: [4.5, 1.4]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, 0.2], speed_m_s: 0.8}
      - {at_s: 3.6, do: face_robot}
    intent: [[4.2, 14]]
  - id: 2
    character: {height_m: 1.8, face: procedural, face_seed: 4, skin_tone: 8, shirt: [0.2, 0.2, 0.6]}
    start_m: [3.2, 2.6]
    start_yaw_deg: -90
    script:
      - {at_s: 2, do: leave, target_m: [3.2, -2.6], speed_m_s: 1.1}
