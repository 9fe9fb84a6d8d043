# A person far away (7 m) walks in and stops at 2 m facing the robot (seed: 400..10000 mm).
name: far walker comes in
description: Starts 7 m away, walks to 2 m, faces the robot.
duration_s: 18
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
room: {size_m: [10, 6, 2.8]}
people:
  - id: 1
    character: {face: photo}
    start_m: [7.0, 0.5]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, 0.0], speed_m_s: 0.7}
      - {at_s: 8, do: face_robot}
    intent: [[8.5, 18]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
  # With interest_stop_hold the stop is judged after the face is held (precision 0.979 on 5 of 5
  # seeds; 0.947 before, when interest came 0.53 s before the labelled intent).
  - {metric: interest.precision, op: ">=", value: 0.95}
  - {metric: interest.f1, op: ">=", value: 0.78}
