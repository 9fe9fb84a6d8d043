# Seed 2.3, claim 3: covering the face (drinking from a glass) does not lose the track, and
# while drinking the person is not interested.
name: drinking from a glass
description: A person faces the robot, drinks for 4 s, then faces it again.
duration_s: 20
frame_rate_hz: 15
seeds: [1, 2, 3, 4, 5]
people:
  - id: 1
    character: {face: photo}
    start_m: [2.0, 0.0]
    script:
      - {at_s: 0, do: face_robot}
      - {at_s: 8, do: drink, duration_s: 4}
    intent: [[0.5, 8], [12.5, 20]]
# Thresholds: what the tracker achieves today, as the median over the five seeds (heed run
# checks the medians), tightened as it improves.
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9,
     known_failure: "heed profile: a stereo mismatch at 0.13 s creates a head state at 0.9 m for the person at 2 m; the horopter it sets keeps its depth self-consistent and the head-shape score keeps it updated, so on seed 2 the person is never tracked at the right depth (3D IDF1 0.87 on seed 1, 0 on seed 2; the seed profile loses that state and finds the person)"}
  - {metric: tracking_3d.clear.frag, op: "<=", value: 0}
  - {metric: interest.precision, op: ">=", value: 0.85}
  - {metric: interest.intervals_attended, op: ">=", value: 2}
