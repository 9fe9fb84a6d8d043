# Seed 2.3, claim 2, with the face shown: people walking by who look at the robot while they
# pass, not interested, are not picked up as interested (walker_by's walker looks where they
# walk; these two turn the head to the camera, which walk_head_box must not take for a profile).
name: walkers glance at the robot
description: >-
  A person crosses at 2.5 m and glances at the robot for about a second mid-way; later another
  crosses back at 3 m looking at the robot as long as the neck allows.
duration_s: 12
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: procedural, face_seed: 3}
    # walker_by's walker (it enters the view at once; walker_by.yaml says why), 1 m/s.
    start_m: [2.5, 1.0]
    start_yaw_deg: -90
    script:
      - {at_s: 0, do: leave, target_m: [2.5, -2.9], speed_m_s: 1.0}
    # The glance: the head turns to the camera (to the walker's right: yaw -atan2(2.5, y) at
    # y = 1 - t) in 0.3 s, follows it to 90 degrees and holds there (the camera drifts 15
    # degrees behind by 1.7 s), and turns back ahead: a frontal face for about 1.1 s.
    head: [[0.4, 0, 0], [0.7, -83, -3], [1.0, -90, -3], [1.7, -90, -3], [2.0, 0, 0]]
  - id: 2
    character: {face: procedural, face_seed: 7, shirt: [0.6, 0.2, 0.2]}
    enter_s: 5
    # Crosses back from the right at 3 m, looking at the camera from the start (46 degrees to
    # the left of the way, atan2(3, -y)) to where it passes the robot (90 degrees), then holds
    # the head at 90 degrees: the camera drifts behind it, 34 degrees at y = 2 m.
    start_m: [3.0, -2.9]
    start_yaw_deg: 90
    script:
      - {at_s: 5, do: leave, target_m: [3.0, 2.9], speed_m_s: 1.0}
    head: [[5.0, 46, -3], [6.0, 58, -3], [7.0, 73, -3], [7.9, 90, -3], [10.8, 90, -3]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  # Facing the robot while walking past is not interest: neither walker is attended.
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.0}
  - {metric: interest.attention_unmatched_s, op: "<=", value: 0.0}
  # Both were in view (3.7 s and 5.8 s), so the two checks above mean something.
  - {metric: in_view_s, person: 1, op: ">=", value: 1.0}
  - {metric: in_view_s, person: 2, op: ">=", value: 1.0}
  # Each walker is one track: 3D IDF1 0.92-0.96 on four seeds; on seed 1 a state that formed
  # before the robot slid onto walker 2's face and took over their track (0.73); 0.88-0.96 at
  # seeds 11-15. Boxed as the head is turned (walk_head_box while it looks ahead, the face's box
  # while it shows it, from the crown found in depth once it turned away again,
  # lost_face_box_from_top): 2D HOTA 0.63-0.74, 0.61-0.75 at seeds 11-15 (0.56-0.68 from
  # HeadCentre(T) on the nape).
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.88}
  - {metric: tracking.hota.hota, op: ">=", value: 0.68}
