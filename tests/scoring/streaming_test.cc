// The streaming scorer as the scorer uses it: TrackingStream and AttentionStream fed frame by
// frame (with a spill file, the matches of each frame) give the same doubles as the sequence
// functions EvaluateBoxTracking, EvaluateCentreTracking and ScoreAttention (random sequences:
// ids appearing and disappearing, empty frames, intent and attention switching), keep state
// bounded by the ids rather than the frames, and HOTA's spill file fails naming its path and is
// removed once read. The sequence functions are themselves the streams run over a sequence, so
// the hand-worked figures of tracking_test, interest_test and attention_test check the streams.

#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scoring/run_metrics.h"
#include "heed/scoring/tracking.h"

namespace heed::scoring {
namespace streaming_test {

using ::testing::HasSubstr;

struct Sequence {
  HeadSequence gt, tracker;
  std::vector<std::vector<int>> intent, engaged_heads;
  std::vector<std::optional<int>> interested, followed;
};

// Up to 4 people who come and go, tracker heads near them (some jittered off, some swapped,
// some false), now and then a frame with nobody or no tracker output.
Sequence RandomSequence(std::uint32_t seed, int frames) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Sequence s;
  bool present[4] = {true, false, true, false};
  bool intends[4] = {false, false, false, false};
  int head_of[4] = {10, 11, 12, 13};
  int next_head = 20;
  for (int t = 0; t < frames; ++t) {
    std::vector<HeadObservation> g, k;
    std::vector<int> intent, engaged;
    std::optional<int> interested, followed;
    const bool empty_gt = u(rng) < 0.05, empty_tracker = u(rng) < 0.05;
    for (int p = 0; p < 4; ++p) {
      if (u(rng) < 0.03) present[p] = !present[p];
      if (u(rng) < 0.04) intends[p] = !intends[p];
      if (u(rng) < 0.01) head_of[p] = next_head++;  // the tracker loses the person, a new id
      if (intends[p]) intent.push_back(p + 1);
      if (!present[p] || empty_gt) continue;
      HeadObservation h;
      h.id = p + 1;
      h.box_px = {40.0 * p + 5.0 * std::sin(0.1 * t), 50.0, 30.0, 30.0};
      h.p_WoH_W_mm = {400.0 * p, 100.0 * std::cos(0.05 * t), 2000.0};
      g.push_back(h);
      if (empty_tracker || u(rng) < 0.1) continue;
      HeadObservation k_h = h;
      k_h.id = head_of[p];
      const double jitter = u(rng) < 0.1 ? 25.0 : 4.0 * u(rng);
      k_h.box_px.left_px += jitter;
      k_h.p_WoH_W_mm.x() += 12.0 * jitter;
      k.push_back(k_h);
      if (u(rng) < 0.3) engaged.push_back(k_h.id);
      if (!interested && intends[p] && u(rng) < 0.8) interested = k_h.id;
      if (!followed && u(rng) < 0.7) followed = k_h.id;
    }
    if (!empty_tracker && u(rng) < 0.1) {
      HeadObservation f;
      f.id = 90 + static_cast<int>(u(rng) * 3);
      f.box_px = {300.0, 10.0, 20.0, 20.0};
      f.p_WoH_W_mm = {-3000.0, 0.0, 1000.0};
      k.push_back(f);
      if (u(rng) < 0.3) interested = f.id;  // attention on no person
      engaged.push_back(f.id);
    }
    s.gt.frames.push_back(g);
    s.tracker.frames.push_back(k);
    s.intent.push_back(intent);
    s.engaged_heads.push_back(engaged);
    s.interested.push_back(interested);
    s.followed.push_back(followed);
  }
  return s;
}

// Frame t's attention data through its 3D matches (as the scorer builds it).
AttentionFrame AttentionOf(const Sequence& s, std::size_t t, const FrameMatches& m) {
  AttentionFrame a;
  a.time_s = 0.1 * static_cast<double>(t) + (t % 7 == 3 ? 0.03 : 0.0);
  a.intent_gt_ids = s.intent[t];
  a.attending = s.interested[t].has_value();
  if (a.attending) {
    a.attended_gt_id = GtIdOfTracker(m, *s.interested[t]);
    a.attended_tracker_id = s.interested[t];
  }
  if (s.followed[t]) a.followed_gt_id = GtIdOfTracker(m, *s.followed[t]);
  a.framing_group = !s.followed[t] && t % 3 != 0;  // a group framed in most unfollowed frames
  for (const HeadObservation& h : s.gt.frames[t]) {
    a.visible_gt_ids.push_back(h.id);
    a.face_centres_px.push_back({h.id, h.box_px.left_px + 15.0, 65.0});
    a.bearings.push_back({h.id, 0.01 * h.box_px.left_px, 0.02});
  }
  for (const Match& x : m) a.tracked_gt_ids.push_back(x.gt_id);
  a.pan_rad = 0.4 + 0.001 * static_cast<double>(t % 50);
  a.tilt_rad = 0.02;
  for (int head : s.engaged_heads[t]) {
    const std::optional<int> id = GtIdOfTracker(m, head);
    if (id) {
      a.engaged_gt_ids.push_back(*id);
    } else {
      ++a.engaged_unmatched;
    }
  }
  a.pictures = t % 40 < 10 ? 1 : 0;
  a.pictures_in_view = t % 40 < 5 ? 1 : 0;
  return a;
}

CentringParams Centring() {
  CentringParams c;
  c.image_width_px = 320.0;
  c.image_height_px = 240.0;
  c.cx_px = 160.0;
  c.cy_px = 120.0;
  c.band_fraction = 0.2;
  return c;
}

const std::vector<int> kPersons = {1, 2, 3, 4};

RunScores Batch(const Sequence& s) {
  RunScores r;
  std::vector<FrameMatches> matches;
  r.tracking = EvaluateBoxTracking(s.gt, s.tracker);
  r.tracking_3d = EvaluateCentreTracking(s.gt, s.tracker, {}, &matches);
  std::vector<AttentionFrame> frames;
  for (std::size_t t = 0; t < matches.size(); ++t) frames.push_back(AttentionOf(s, t, matches[t]));
  ScoreAttention(frames, Centring(), kPersons, &r);
  return r;
}

RunScores Streamed(const Sequence& s, const std::string& spill = "") {
  TrackingStream box(BoxTrackingParams{}, spill.empty() ? "" : spill + "-2d");
  TrackingStream centre(CentreTrackingParams{}, spill.empty() ? "" : spill + "-3d");
  AttentionStream attention(Centring(), kPersons, spill.empty() ? "" : spill + "-attention");
  for (std::size_t t = 0; t < s.gt.frames.size(); ++t) {
    box.Add(s.gt.frames[t], s.tracker.frames[t]);
    const FrameMatches m = centre.Add(s.gt.frames[t], s.tracker.frames[t]);
    attention.Add(AttentionOf(s, t, m));
  }
  RunScores r;
  r.tracking = box.Result();
  r.tracking_3d = centre.Result();
  attention.Result(&r);
  return r;
}

TEST(StreamingTest, StreamsGiveTheBatchDoublesOnRandomSequences) {
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    const Sequence s = RandomSequence(seed, 150 + 40 * static_cast<int>(seed));
    const nlohmann::json batch = Batch(s);
    const nlohmann::json streamed = Streamed(s);
    // json compares numbers exactly: every double the same bits.
    EXPECT_EQ(batch, streamed) << "seed " << seed << "\nbatch:    " << batch.dump()
                               << "\nstreamed: " << streamed.dump();
    // The figures are not trivial: some matches, intervals and gaps.
    EXPECT_GT(batch["tracking_3d"]["clear"]["tp"].get<int>(), 0);
    EXPECT_GT(batch["interest"]["intervals"].size(), 0u);
  }
}

TEST(StreamingTest, ShortAndEmptySequencesAsBatch) {
  for (int frames : {0, 1, 2, 3}) {
    const Sequence s = RandomSequence(7, frames);
    EXPECT_EQ(nlohmann::json(Batch(s)), nlohmann::json(Streamed(s))) << frames << " frames";
  }
  // Nobody at all, and no tracker output at all.
  Sequence none = RandomSequence(3, 40);
  for (auto& f : none.tracker.frames) f.clear();
  EXPECT_EQ(nlohmann::json(Batch(none)), nlohmann::json(Streamed(none)));
  for (auto& f : none.gt.frames) f.clear();
  EXPECT_EQ(nlohmann::json(Batch(none)), nlohmann::json(Streamed(none)));
}

TEST(StreamingTest, SpillFileGivesTheSameAndIsRemoved) {
  const std::string stem = ::testing::TempDir() + "/streaming_test_hota";
  const Sequence s = RandomSequence(5, 300);
  const RunScores streamed = Streamed(s, stem);
  EXPECT_GT(streamed.following.frames, 100);  // the lags' medians come from their spill files
  EXPECT_EQ(nlohmann::json(Batch(s)), nlohmann::json(streamed));
  EXPECT_FALSE(std::filesystem::exists(stem + "-2d"));
  EXPECT_FALSE(std::filesystem::exists(stem + "-3d"));
  EXPECT_FALSE(std::filesystem::exists(stem + "-attention-pan-lag.spill"));
  EXPECT_FALSE(std::filesystem::exists(stem + "-attention-tilt-lag.spill"));
  {
    HotaStream dropped(stem + "-dropped");  // never read: removed with the stream
    EXPECT_TRUE(std::filesystem::exists(stem + "-dropped"));
  }
  EXPECT_FALSE(std::filesystem::exists(stem + "-dropped"));
}

TEST(StreamingTest, SpillFileThatCannotBeWrittenNamesThePath) {
  const std::string path = ::testing::TempDir() + "/no_such_folder/run-2d.spill";
  try {
    TrackingStream stream(BoxTrackingParams{}, path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  // Full once open: /dev/full takes the open and fails every write. The stream's end must not
  // delete the device node (it once did, run as root).
  if (!std::filesystem::is_character_file("/dev/full"))
    GTEST_SKIP() << "/dev/full is missing (mknod -m 666 /dev/full c 1 7): the full-device case "
                    "is not checked";
  {
    HotaStream full("/dev/full");
    SimilarityFrame f;
    f.gt_ids = {1};
    f.tracker_ids = {2};
    f.similarity = Eigen::MatrixXd::Constant(1, 1, 0.5);
    try {
      for (int t = 0; t < 100000; ++t) full.Add(f);  // fills the stream's buffer, then fails
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("/dev/full"));
    }
  }
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full")) << "the spill deleted /dev/full";
}

// A scene of fixed ids repeated: what the streams hold after 1,000 frames and after 10,000.
// `follow`: person 1 followed throughout, the attention stream's lags spilled (`spill`) or held.
std::size_t RetainedAfter(int frames, bool follow = false, bool spill = true) {
  TrackingStream box(BoxTrackingParams{}, ::testing::TempDir() + "/streaming_retained-2d");
  TrackingStream centre(CentreTrackingParams{}, ::testing::TempDir() + "/streaming_retained-3d");
  AttentionStream attention(Centring(), kPersons,
                            spill ? ::testing::TempDir() + "/streaming_retained-attention" : "");
  const Sequence s = RandomSequence(11, 200);
  for (int t = 0; t < frames; ++t) {
    const std::size_t i = static_cast<std::size_t>(t % 200);
    // Fixed tracker ids (the random sequence's tracker heads, ids mapped onto 4), nobody
    // followed (the following keeps one lag per following frame, for its exact medians).
    std::vector<HeadObservation> k = s.tracker.frames[i];
    for (HeadObservation& h : k) h.id = 100 + h.id % 4;
    std::sort(k.begin(), k.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    k.erase(
        std::unique(k.begin(), k.end(), [](const auto& a, const auto& b) { return a.id == b.id; }),
        k.end());
    box.Add(s.gt.frames[i], k);
    const FrameMatches m = centre.Add(s.gt.frames[i], k);
    AttentionFrame a = AttentionOf(s, i, m);
    a.time_s = 0.1 * t;
    a.followed_gt_id.reset();
    if (follow) {
      a.followed_gt_id = 1;
      a.bearings = {{1, 0.3 + 0.001 * (t % 17), 0.01}};
    }
    a.intent_gt_ids = {1};  // one interval over the whole run
    attention.Add(std::move(a));
  }
  return box.retained() + centre.retained() + attention.retained();
}

TEST(StreamingTest, RetainedStateDoesNotGrowWithFrames) {
  const std::size_t thousand = RetainedAfter(1000);
  EXPECT_GT(thousand, 0u);
  EXPECT_EQ(thousand, RetainedAfter(10000));
}

TEST(StreamingTest, SpilledLagsAreNotRetainedWhileFollowing) {
  // Held in memory the lags grow with the following frames (two a frame); spilled they do not.
  EXPECT_EQ(RetainedAfter(10000, true, false) - RetainedAfter(1000, true, false), 2u * 9000u);
  const std::size_t thousand = RetainedAfter(1000, true);
  EXPECT_EQ(thousand, RetainedAfter(10000, true));
  EXPECT_EQ(thousand, RetainedAfter(1000));
}

}  // namespace streaming_test
}  // namespace heed::scoring
