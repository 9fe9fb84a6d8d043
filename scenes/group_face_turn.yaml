# Three people talk in a group, facing each other (sideways to the robot, the third turned 38
# degrees from it); one turns the face to the robot for 0.8 s and back. Nobody intends to
# interact: the brief glance must not draw attention.
name: brief face turn in a group
description: A group of three talks; one glances at the robot for 0.8 s.
duration_s: 10
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo, shirt: [0.2, 0.3, 0.6]}
    start_m: [3.0, 0.55]
    script:
      - {at_s: 0, do: face_point, target_m: [3.0, 0.0]}
  - id: 2
    character: {height_m: 1.68, face: procedural, face_seed: 3, hair: long, shirt: [0.6, 0.2, 0.25]}
    start_m: [3.0, -0.55]
    script:
      - {at_s: 0, do: face_point, target_m: [3.0, 0.0]}
      - {at_s: 5, do: look_at_robot}
      - {at_s: 5.8, do: look_away, yaw_deg: 0}
  - id: 3
    character: {height_m: 1.8, skin_tone: 7, face: photo, shirt: [0.3, 0.3, 0.3]}
    start_m: [3.45, 0.45]
    script:
      - {at_s: 0, do: face_point, target_m: [3.0, 0.0]}
# Thresholds: what the heed profile should meet and meets on the median (five seeds: attention
# without intent 0 s on every seed). The turned heads count as people from their first profile
# face (profile_faces: 3D IDF1 0.68-0.89, median 0.79, 2D MOTA median 0.65, where without it
# only the glancing head counted from 5.2 s: 0.28 and 0.16 on every seed).
expect:
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.5}
  - {metric: attention.attending_s, during_s: [5, 10], op: "<=", value: 0.5}
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.7}
  - {metric: tracking.clear.mota, op: ">=", value: 0.55}
  # While the unit frames the group (tracked_reason "group", nobody followed), every tracked
  # face is inside the image by 10 % of its size: 1.0 on each of the five seeds.
  - {metric: centring.group_framed_fraction, op: ">=", value: 0.9}
