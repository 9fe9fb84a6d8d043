# Seed 2.3, claim 6: works under different lighting. The light dims to 40 % mid-run.
name: lighting change
description: A person faces the robot while the room light fades from full to 40 %.
duration_s: 16
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
lights:
  - {type: point, position_m: [1.5, 0, 2.6], intensity: [[0, 1.0], [6, 1.0], [10, 0.4]]}
  - {type: directional, position_m: [0.3, -0.5, -1], intensity: 0.4}
people:
  - id: 1
    character: {face: photo}
    start_m: [2.2, 0.3]
    script:
      - {at_s: 0, do: face_robot}
    intent: [[0.5, 16]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.95}
  - {metric: interest.f1, op: ">=", value: 0.9}
  - {metric: interest.precision, op: ">=", value: 0.95}
