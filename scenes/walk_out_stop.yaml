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
# Thresholds: what the heed profile should meet. Measured today (heed profile, five seeds): seeds 1
# and 3 follow the person and attend again 0.4-0.6 s after they turn (F1 0.90); seeds 2, 4 and 5
# lose them in the walk and never find them again (F1 0.29-0.30).
expect:
  - {metric: interest.intervals_attended, op: ">=", value: 2, known_failure: "no search: a head that left the view is not looked for (3 of 5 seeds never attend again)"}
  - {metric: interest.f1, op: ">=", value: 0.8, known_failure: "no search: lost in the walk on 3 of 5 seeds, never found again (median F1 0.30)"}
  # Over the seeds that attend again at all (the count is shown beside the median).
  - {metric: attended_after_s, person: 1, during_s: [5.5, 12], op: "<=", value: 2}
