# Seed 2.3, claim 2: people walking by, not interested, are not picked up as interested.
name: walker passes by
description: A person crosses the room at 2.5 m without looking at the robot.
duration_s: 12
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: procedural, face_seed: 3}
    # Starts just outside the view's left edge (half-width 0.69 m at 2.5 m) and enters it at
    # once: a walker who crossed later could pass while the head looks elsewhere (the heed
    # profile's search leaves the first view after one exploration cycle with nobody), and
    # the check below would then hold without anyone having been seen.
    start_m: [2.5, 1.0]
    start_yaw_deg: -90
    script:
      - {at_s: 0, do: walk_to, target_m: [2.5, -2.6], speed_m_s: 1.0}
      - {at_s: 6, do: leave, target_m: [3.5, -2.8], speed_m_s: 1.0}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.0}
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
  # The walker was in view (about 1.5 s), so the two checks above mean something.
  - {metric: in_view_s, person: 1, op: ">=", value: 1.0}
  # The heed profile tracks the walker from soon after they enter (walker_silhouette: counted
  # at the first walking pass): 3D IDF1 0.90-0.93 on the five seeds, 0.88-0.98 at seeds 11-15;
  # boxed in profile (walk_head_box): 2D HOTA 0.70-0.73, 0.54-0.75 at seeds 11-15.
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.88}
  - {metric: tracking.hota.hota, op: ">=", value: 0.5}
