// Spill files: the exact order statistics of ValueSpill against sorting, its errors, and the
// report's samples read back from a SampleSpill.

#include "heed/scoring/spill.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/scoring/policy.h"
#include "heed/scoring/report.h"

namespace heed::scoring {
namespace spill_test {

using ::testing::HasSubstr;

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/spill_test_" + name; }

// Random values of one kind: 0 many ties (a few integers), 1 wide (random exponents, both
// signs), 2 lags (non-negative, zeros among them), 3 timings (positive milliseconds).
std::vector<double> RandomValues(std::mt19937* rng, int kind, std::size_t n) {
  std::vector<double> v;
  std::uniform_int_distribution<int> small(-3, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (std::size_t i = 0; i < n; ++i) {
    switch (kind) {
      case 0:
        v.push_back(small(*rng));
        break;
      case 1:
        v.push_back((unit(*rng) < 0.5 ? -1.0 : 1.0) * unit(*rng) * std::pow(10.0, exponent(*rng)));
        break;
      case 2:
        v.push_back(unit(*rng) < 0.2 ? 0.0 : std::abs(unit(*rng) - 0.5) * 12.0);
        break;
      default:
        v.push_back(5.0 + 40.0 * unit(*rng) * unit(*rng));
        break;
    }
  }
  return v;
}

TEST(SpillTest, MedianFromTheFileEqualsSorting) {
  std::mt19937 rng(13);
  for (int kind = 0; kind < 4; ++kind) {
    for (std::size_t n : {1u, 2u, 3u, 4u, 10u, 101u, 1000u, 5001u}) {
      const std::vector<double> v = RandomValues(&rng, kind, n);
      ValueSpill spilled(Temp("median"));
      ValueSpill held;
      for (double x : v) {
        spilled.Add(x);
        held.Add(x);
      }
      EXPECT_EQ(spilled.retained(), 0u);
      EXPECT_EQ(held.retained(), n);
      // Against the batch metrics' medians (policy.h), which sort the values.
      EXPECT_EQ(*spilled.Median(), *scoring::Median(v))
          << "kind " << kind << ", " << n << " values";
      EXPECT_EQ(*held.Median(), *scoring::Median(v));
      EXPECT_EQ(spilled.UpperMedian(), scoring::UpperMedian(v));
      EXPECT_EQ(held.UpperMedian(), scoring::UpperMedian(v));
      EXPECT_EQ(*spilled.Max(), *std::max_element(v.begin(), v.end()));
    }
  }
}

TEST(SpillTest, EveryRankAndAddingAfterReading) {
  std::mt19937 rng(5);
  std::vector<double> v = RandomValues(&rng, 1, 200);
  const std::vector<double> more = RandomValues(&rng, 0, 57);
  ValueSpill spill(Temp("ranks"));
  for (double x : v) spill.Add(x);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(spill.KthSmallest(k), sorted[k]);
  for (double x : more) spill.Add(x);  // appended after the reads
  v.insert(v.end(), more.begin(), more.end());
  sorted = v;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(spill.size(), sorted.size());
  for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(spill.KthSmallest(k), sorted[k]);
  EXPECT_THROW(spill.KthSmallest(sorted.size()), std::out_of_range);
  // Infinities order too; NaN has no place.
  ValueSpill inf(Temp("inf"));
  inf.Add(std::numeric_limits<double>::infinity());
  inf.Add(-std::numeric_limits<double>::infinity());
  inf.Add(-0.0);
  EXPECT_EQ(inf.KthSmallest(0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(inf.KthSmallest(1), 0.0);
  EXPECT_EQ(inf.KthSmallest(2), std::numeric_limits<double>::infinity());
  EXPECT_THROW(inf.Add(std::nan("")), std::invalid_argument);
}

TEST(SpillTest, EmptyCreatesNoFileAndTheFileGoesWithItsOwner) {
  const std::string path = Temp("owner");
  {
    ValueSpill spill(path);
    EXPECT_FALSE(spill.Median().has_value());
    EXPECT_EQ(spill.UpperMedian(), 0.0);
    EXPECT_FALSE(std::filesystem::exists(path));  // created on the first value
    spill.Add(1.5);
    EXPECT_TRUE(std::filesystem::exists(path));
    ValueSpill moved = std::move(spill);
    EXPECT_EQ(*moved.Median(), 1.5);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SpillTest, SpillThatCannotBeWrittenOrReadBackNamesThePath) {
  const std::string missing = Temp("no_such_folder") + "/lags.spill";
  ValueSpill values(missing, "the lags");
  try {
    values.Add(1.0);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing));
    EXPECT_THAT(e.what(), HasSubstr("the lags"));
  }
  SampleSpill samples(missing);
  try {
    samples.Add(ReportSample{});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing));
  }
  // Cut short after being read once: the next read fails, naming the file.
  const std::string cut = Temp("cut");
  ValueSpill shortened(cut);
  for (int i = 0; i < 100; ++i) shortened.Add(i);
  EXPECT_EQ(*shortened.Median(), 49.5);
  std::filesystem::resize_file(cut, 80);
  try {
    shortened.Median();
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(cut));
    EXPECT_THAT(e.what(), HasSubstr("cannot read back"));
  }
  const std::string cut_samples = Temp("cut_samples");
  SampleSpill s(cut_samples);
  for (int i = 0; i < 10; ++i) {
    ReportSample sample;
    sample.time_s = 0.1 * i;
    s.Add(sample);
  }
  int seen = 0;
  s.ForEach([&](const ReportSample&) { ++seen; });
  EXPECT_EQ(seen, 10);
  std::filesystem::resize_file(cut_samples, 30);
  try {
    s.ForEach([](const ReportSample&) {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(cut_samples));
  }
}

// Random samples: every optional field present or not, id lists of 0 to 3.
std::vector<ReportSample> RandomSamples(std::uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> id(1, 3), count(0, 3), coin(0, 3);
  std::uniform_real_distribution<double> angle(-40.0, 40.0), step(0.02, 0.1);
  std::vector<ReportSample> samples;
  double t = step(rng);
  for (int i = 0; i < n; ++i) {
    ReportSample s;
    s.time_s = t;
    t += step(rng);
    for (int k = count(rng); k > 0; --k) s.intent_gt_ids.push_back(id(rng));
    for (int k = count(rng); k > 0; --k) s.tracked_gt_ids.push_back(id(rng));
    if (coin(rng) > 0) s.interested_gt_id = id(rng);
    s.interest_unmatched = !s.interested_gt_id && coin(rng) == 0;
    if (coin(rng) > 0) s.attended_gt_id = id(rng);
    s.attending_unmatched = !s.attended_gt_id && coin(rng) == 0;
    for (std::optional<double>* v :
         {&s.pan_deg, &s.tilt_deg, &s.bearing_pan_deg, &s.bearing_tilt_deg, &s.commanded_pan_deg,
          &s.commanded_tilt_deg}) {
      if (coin(rng) > 0) *v = angle(rng);
    }
    samples.push_back(s);
  }
  return samples;
}

bool Same(const ReportSample& a, const ReportSample& b) {
  return a.time_s == b.time_s && a.intent_gt_ids == b.intent_gt_ids &&
         a.interested_gt_id == b.interested_gt_id && a.interest_unmatched == b.interest_unmatched &&
         a.attended_gt_id == b.attended_gt_id && a.attending_unmatched == b.attending_unmatched &&
         a.tracked_gt_ids == b.tracked_gt_ids && a.pan_deg == b.pan_deg &&
         a.tilt_deg == b.tilt_deg && a.bearing_pan_deg == b.bearing_pan_deg &&
         a.bearing_tilt_deg == b.bearing_tilt_deg && a.commanded_pan_deg == b.commanded_pan_deg &&
         a.commanded_tilt_deg == b.commanded_tilt_deg;
}

TEST(SpillTest, OnlyARegularFileIsRemoved) {
  // What a spill's path names may be something that was there before: a folder, or a device
  // (/dev/full, which the tests use for a full disk). The spill's end leaves those alone.
  const std::string dir = ::testing::TempDir() + "/spill_test_a_folder";
  std::filesystem::create_directories(dir);
  RemoveSpillFile(dir);
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  std::filesystem::remove(dir);
  if (!std::filesystem::is_character_file("/dev/full"))
    GTEST_SKIP() << "/dev/full is missing (mknod -m 666 /dev/full c 1 7): the device case is "
                    "not checked";
  {
    SpillFile full("/dev/full", "values");
    const std::vector<char> block(1 << 20, 'x');
    try {
      for (int i = 0; i < 64; ++i) full.Write(block.data(), block.size());
      full.Rewind();
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("/dev/full: cannot write"));
    }
  }
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full")) << "the spill deleted /dev/full";
}

TEST(SpillTest, SamplesReadBackAsWritten) {
  const std::vector<ReportSample> samples = RandomSamples(3, 500);
  const std::string path = Temp("samples");
  {
    SampleSpill spill(path);
    for (const ReportSample& s : samples) spill.Add(s);
    for (int pass = 0; pass < 2; ++pass) {
      std::size_t i = 0;
      spill.ForEach([&](const ReportSample& s) {
        ASSERT_LT(i, samples.size());
        EXPECT_TRUE(Same(s, samples[i])) << "sample " << i;
        ++i;
      });
      EXPECT_EQ(i, samples.size());
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SpillTest, ReportFromTheSpillHasTheInMemoryBytes) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    ReportInput held;
    held.title = "random run";
    held.persons = seed == 2 ? std::vector<ReportPerson>{}
                             : std::vector<ReportPerson>{{1, "one"}, {2, "two"}, {3, "three"}};
    held.samples = RandomSamples(seed, seed == 3 ? 1 : 700);
    auto spill = std::make_shared<SampleSpill>(Temp("report_" + std::to_string(seed)));
    for (const ReportSample& s : held.samples) spill->Add(s);
    ReportInput spilled = held;
    spilled.samples.clear();
    spilled.sample_spill = spill;
    const std::string bytes = BuildHtmlReport(held);
    if (seed != 3) {
      EXPECT_THAT(bytes, HasSubstr("<polyline"));
    }
    EXPECT_EQ(bytes, BuildHtmlReport(spilled)) << "seed " << seed;
    // A multi-seed report's per-run plots, and a summary page's.
    ReportInput seeds_held, seeds_spilled;
    seeds_held.persons = seeds_spilled.persons = held.persons;
    seeds_held.run_plots = {{"seed 1", "seed_1/report.html", held.samples}, {"seed 2", "", {}}};
    seeds_spilled.run_plots = {{"seed 1", "seed_1/report.html", {}, spill}, {"seed 2", "", {}}};
    EXPECT_EQ(BuildHtmlReport(seeds_held), BuildHtmlReport(seeds_spilled));
    SummaryPageInput page_held, page_spilled;
    page_held.run_plots = seeds_held.run_plots;
    page_spilled.run_plots = seeds_spilled.run_plots;
    EXPECT_EQ(BuildSummaryPage(page_held), BuildSummaryPage(page_spilled));
  }
}

TEST(SpillTest, SpilledSamplesAreValidatedAsHeldOnes) {
  std::vector<ReportSample> samples = RandomSamples(4, 20);
  samples[7].time_s = samples[6].time_s;
  ReportInput held;
  held.samples = samples;
  ReportInput spilled;
  auto spill = std::make_shared<SampleSpill>(Temp("invalid"));
  for (const ReportSample& s : samples) spill->Add(s);
  spilled.sample_spill = spill;
  std::string held_error, spilled_error;
  try {
    BuildHtmlReport(held);
  } catch (const std::invalid_argument& e) {
    held_error = e.what();
  }
  try {
    BuildHtmlReport(spilled);
  } catch (const std::invalid_argument& e) {
    spilled_error = e.what();
  }
  EXPECT_THAT(held_error, HasSubstr("report sample 7"));
  EXPECT_EQ(held_error, spilled_error);
}

}  // namespace spill_test
}  // namespace heed::scoring
