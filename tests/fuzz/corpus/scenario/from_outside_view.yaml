# A person approaches from outside the field of view (the robot's left), walks into it and
# faces the robot: the tracker must pick them up as they enter and turn the pan/tilt to centre
# them. (The seed has no search behaviour: a person who never enters the 31-degree view is never
# acquired. That limitation is not a scenario here; tracker/README.md says so.)
name: approach from outside the view
description: Starts 2.7 m away at 54 degrees to the left, outside the 31-degree view, walks in to 10 degrees left and faces the robot.
duration_s: 18
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo}
    start_m: [1.6, 2.2]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, 0.35], speed_m_s: 0.5}
      - {at_s: 4.5, do: face_robot}
    intent: [[5, 18]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves. Centring is low because the head state's
# position sits below the face (tracker/README.md).
expect:
  - {metric: centring.time_to_acquire_s, op: "<=", value: 2.0}
  - {metric: interest.f1, op: ">=", value: 0.9}
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.0}
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.85}
  - {metric: centring.centred_fraction, op: ">=", value: 0.3}
