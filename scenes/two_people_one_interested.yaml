# Seed 2.3, claim 1: several people are tracked; attention stays on one.
name: two people, one interested
description: Person 1 comes to the robot and faces it; person 2 stands to the side, turned away.
duration_s: 18
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {height_m: 1.78, face: photo, shirt: [0.2, 0.3, 0.6]}
    start_m: [4.5, 1.0]
    script:
      - {at_s: 0, do: walk_to, target_m: [2.0, 0.2], speed_m_s: 0.8}
      - {at_s: 4, do: face_robot}
    intent: [[4.5, 18]]
  - id: 2
    character: {height_m: 1.65, face: procedural, face_seed: 5, shirt: [0.6, 0.2, 0.2], hair: long}
    # In view beside person 1 the whole run (at [2.8, -1.0] they were 20 degrees to the side,
    # outside the 31-degree view, so nothing here tested a second person in view).
    start_m: [3.0, -0.3]
    start_yaw_deg: 90
    script:
      - {at_s: 0, do: stand}
      - {at_s: 8, do: walk_to, target_m: [3.3, -0.6], speed_m_s: 0.5}
      - {at_s: 10, do: look_away, yaw_deg: 80}
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  # Person 2 shows the robot the back of their head: with body_silhouette (tracker/README.md) a
  # head standing free before the background above a body counts as a person without a face
  # (3D IDF1 0.68 -> 0.95 over the five seeds). The unit's first turn to person 1 pushes them to
  # the image's edge and their state is lost; with explore_after_turn the cycle after the turn
  # back finds them again sooner (3D IDF1 0.95 -> 0.97-0.98, tracked
  # 0.79-0.83 -> 0.92-0.94 of their frames on seeds 2-5, 0.86-0.94 on seeds 11 and 13-15; seeds 1
  # and 12, 0.45 and 0.37, lose them again after their walk).
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.96}
  - {metric: tracked_ratio, person: 2, op: ">=", value: 0.88}
  # Person 1 is tracked from the start without an identity switch, and person 2 is in view.
  - {metric: tracked_ratio, person: 1, op: ">=", value: 0.95}
  - {metric: idsw, person: 1, op: "<=", value: 0}
  - {metric: in_view_s, person: 2, op: ">=", value: 12}
  - {metric: interest.precision, op: ">=", value: 0.95}
  - {metric: interest.attention_switches, op: "<=", value: 0}
  - {metric: interest.attention_without_intent_s, op: "<=", value: 0.5}
