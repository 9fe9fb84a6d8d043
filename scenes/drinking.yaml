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
# checks the medians), tightened as it improves. The heed profile measured 3D IDF1 0.99, interest
# precision 0.94 on each of the five seeds (face_size_depth re-seats the wrong-depth head state a
# stereo mismatch creates at 0.13 s).
expect:
  - {metric: tracking_3d.identity.idf1, op: ">=", value: 0.9}
  - {metric: tracking_3d.clear.frag, op: "<=", value: 0}
  - {metric: interest.precision, op: ">=", value: 0.85}
  - {metric: interest.intervals_attended, op: ">=", value: 2}
