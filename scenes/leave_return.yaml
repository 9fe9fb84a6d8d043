# A person who leaves and returns: attention is lost, then regained.
name: leaves and returns
description: Faces the robot, walks out of view, comes back and faces it again.
duration_s: 24
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo}
    start_m: [2.0, 0.0]
    script:
      - {at_s: 0, do: face_robot}
      - {at_s: 7, do: walk_to, target_m: [2.5, 2.6], speed_m_s: 1.0}
      - {at_s: 11, do: walk_to, target_m: [2.0, 0.1], speed_m_s: 1.0}
      - {at_s: 14, do: face_robot}
    intent: [[0.5, 7], [14.5, 24]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves. The heed profile measured interest F1 0.95-0.97
# and precision 1.0 on the five seeds with face_size_depth and report_head_centre (measured
# together; before them seeds 2 and 3 reached F1 0.58-0.59).
expect:
  - {metric: interest.intervals_attended, op: ">=", value: 2}
  - {metric: interest.f1, op: ">=", value: 0.93}
  - {metric: interest.precision, op: ">=", value: 0.95}
  # Measured and shown, never failing (check: report): how fast attention returns after the
  # person comes back, how long it drops while they intend, and how the pan/tilt follows.
  - {metric: latency_s, person: 1, interval: 2, check: report}
  - {metric: gap_longest_s, person: 1, check: report}
  - {metric: attended_after_s, person: 1, during_s: [14.5, 24], check: report, op: "<=", value: 2.0}
  - {metric: following.pan_lag_median_deg, check: report}
  - {metric: engagement.f1, check: report}
