# A known limit of the heed profile, kept out of the suite: two people talk face to face at
# 2.6 m (each in profile to the robot); at 6 s one turns to the robot and stays. Measured (heed
# profile, five seeds, December 25): interest F1 0.97, but 2D MOTA 0.80 (0.64-0.86) and 3D
# IDF1 0.69-0.72: person 1 changes identity once on every seed, and 33-60 frames a seed carry a
# box that misses the truth's (a false box and a miss at once). On seed 1, from about 3 s,
# person 1's reported box (in profile at the image's left edge) flips between the head and
# 31-32 px below it (the neck) every two to four frames, the head state with it; at the turn a
# new state forms on the face and the old one is lost (the identity change). The cause of the
# flips is not established. tracker/README.md, "Known limits, measured".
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
