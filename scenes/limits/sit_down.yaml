# A known limit of the heed profile, kept out of the suite (scenes/*.yaml) because the profile
# fails it: a person who walks up, faces the robot and sits down while still facing it.
# Measured (heed profile, five seeds, December 25): tracked throughout (MOTA 0.99), interest F1
# 0.45 on four seeds: the frontal cascade finds no face on the seated person (0-4 of 30 tries;
# the face is lit from above by the ceiling light), so interest is lost at the sitting. Seed 3
# finds the face and is attended again (F1 0.93, cover_gap_per_posture; 0.45 without it).
# tracker/README.md, "Known limits, measured".
name: sit down facing the robot
description: Walks up, faces the robot, sits down while still facing it.
duration_s: 16
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {height_m: 1.7, face: photo, skin_tone: 4}
    start_m: [4.2, -1.0]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.2, -0.1], speed_m_s: 0.9}
      - {at_s: 3, do: face_robot}
      - {at_s: 7, do: sit}
    intent: [[3.5, 16]]
