# A known limit of the heed profile, kept out of the suite: very dark skin (tone 9) with an afro
# and glasses in a room lit at 45 %. Measured (heed profile, five seeds, December 25, with
# shape_face_offset): 3D IDF1 1.00, interest F1 0.97, 2D MOTA 0.99, 2D HOTA 0.67: while the face is
# frontal the reported box sits 4-5 px above the truth's (14-15 px, HOTA 0.61, before
# shape_face_offset). With short hair (and the glasses) HOTA 0.81, 1-2 px above. The skin model
# learnt from the face takes in the afro's brown hair (brighter than the cheeks, within the
# model's chromaticity), about 3 px, and the afro's volume in T's depth mean the rest.
# tracker/README.md, "Known limits, measured" and "The head's shape between face tries, measured".
name: dark skin, afro and glasses in dim light
description: A dark-skinned person with an afro and glasses faces the robot in a dim room.
duration_s: 14
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
lights:
  - {type: point, position_m: [1.5, 0, 2.6], intensity: 0.45}
  - {type: directional, position_m: [0.3, -0.5, -1], intensity: 0.18}
ambient: {intensity: 0.45}
people:
  - id: 1
    character: {height_m: 1.78, face: photo, skin_tone: 9, hair: afro, glasses: true}
    start_m: [4.0, -0.8]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.1, 0.0], speed_m_s: 0.7}
      - {at_s: 3.5, do: face_robot}
      - {at_s: 10, do: look_away, yaw_deg: 70}
    intent: [[4.0, 10]]
