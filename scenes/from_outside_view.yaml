# A person approaches from outside the field of view (the robot's left) and faces it: the
# pan/tilt must turn to acquire them.
name: approach from outside the view
description: Starts 2.2 m away at 50 degrees to the left, outside the 31-degree view, then faces the robot.
duration_s: 18
frame_rate_hz: 15
seed: 13
people:
  - id: 1
    character: {face: photo}
    start_m: [1.6, 2.2]
    script:
      - {at_s: 0, do: walk_to, target_m: [1.6, 1.2], speed_m_s: 0.5}
      - {at_s: 2, do: face_robot}
    intent: [[2.5, 18]]
# Thresholds are what the tracker achieves today (seed 1, full perception), tightened as it improves.
expect:
  - {metric: centring.centred_fraction, op: ">=", value: 0.5,
     known_failure: "a person who starts outside the view is not explored: exploration only scans the current view"}
