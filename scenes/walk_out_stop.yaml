# A person talks to the robot, walks quickly out of the view to the side and stops there, then
# turns to the robot again: to be found, the tracker must look where the head went.
name: walks out of view and stops
description: Faces the robot, walks quickly 58 degrees to the side, stops and faces it again.
duration_s: 12
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo, shirt: [0.6, 0.25, 0.2]}
    start_m: [2.0, 0.0]
    script:
      - {at_s: 0, do: face_robot}
      - {at_s: 3, do: walk_to, target_m: [1.2, 1.9], speed_m_s: 1.4}
      - {at_s: 5, do: face_robot}
    intent: [[0.5, 3], [5.5, 12]]
# Thresholds: what the heed profile should meet. Measured today (heed profile, five seeds): the
# search follows the walker's path out of the view (head_search, tracker/README.md) and every seed
# attends again 0.47-0.53 s after they turn (F1 0.89-0.92); without it seeds 2, 4 and 5 lost them
# in the walk and never found them again (F1 0.29-0.30).
expect:
  - {metric: interest.intervals_attended, op: ">=", value: 2}
  - {metric: interest.f1, op: ">=", value: 0.8}
  # Over the seeds that attend again at all (the count is shown beside the median).
  - {metric: attended_after_s, person: 1, during_s: [5.5, 12], op: "<=", value: 2}
