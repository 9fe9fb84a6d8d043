# A six-year-old (1.15 m; head 200 x 140 mm by the head-to-stature table of docs/notes.md) stands
# 1.3 m in front of the robot and faces it. At tilt 0 the head is below the view (its crown is
# 13 degrees under the camera's axis, the view's edge 11.75): the tracker must look down for it.
name: child near the robot
description: A child stands close to the robot, head below the view at tilt 0, and faces it.
duration_s: 10
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {height_m: 1.15, age_y: 6, face: photo, hair: short, shirt: [0.2, 0.5, 0.3]}
    start_m: [1.3, 0.15]
    script:
      - {at_s: 0, do: face_robot}
    intent: [[0.5, 10]]
# Thresholds: what the heed profile should meet. Measured (heed profile, five seeds): the
# search's first view below finds the head; with search_startup_cycle the first view is left after
# one exploration cycle (0.27 s) and the seeds attend 1.20-1.33 s after the start (F1 0.92-0.96,
# 3D IDF1 0.99-1.00; 2.67 s without it); without the search the head is never in the image.
expect:
  - {metric: attended_after_s, person: 1, op: "<=", value: 1.5}
  - {metric: interest.f1, op: ">=", value: 0.8}
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.8}
