# A fast walker (2 m/s) crosses close to the robot: never interested.
name: fast walker
description: A person hurries past at 1.8 m, 2 m/s.
duration_s: 8
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: procedural, face_seed: 10}
    # Enters the view (half-width 0.5 m at 1.8 m) 0.2 s in and crosses it in 0.5 s, while the
    # head still looks ahead in both profiles (walker_by.yaml says why that matters).
    start_m: [1.8, 0.9]
    start_yaw_deg: -90
    script:
      - {at_s: 0, do: leave, target_m: [1.8, -2.8], speed_m_s: 2.0}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.0}
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
  # The walker was in view (about 0.5 s), so the two checks above mean something.
  - {metric: in_view_s, person: 1, op: ">=", value: 0.4}
  # Made at the walker's first frame in view (explore_motion_depth) and counted at the first
  # walking pass (walker_silhouette), the next frame: 3D IDF1 0.93 on the five seeds and at
  # seeds 11-15 (0.77 before); boxed in profile (walk_head_box): 2D HOTA 0.78, 0.77-0.79 at
  # seeds 11-15.
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
  - {metric: tracking.hota.hota, op: ">=", value: 0.7}
