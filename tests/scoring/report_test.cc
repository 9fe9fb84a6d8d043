// The HTML report and the JSON conversions.

#include "heed/scoring/report.h"

#include <clocale>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "heed/scoring/json.h"

namespace heed::scoring {
namespace report_test {

using ::testing::HasSubstr;
using ::testing::Not;

// A 1x1 RGBA PNG, and its base64 form as other encoders write it.
const std::vector<std::uint8_t> kPng = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
    0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00,
    0x00, 0x1f, 0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78,
    0xda, 0x63, 0x64, 0x60, 0xf8, 0x5f, 0x0f, 0x00, 0x02, 0x87, 0x01, 0x80, 0xeb, 0x47,
    0xba, 0x92, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
constexpr const char* kPngBase64 =
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg"
    "==";

ReportInput Input() {
  ReportInput in;
  in.title = "<script>alert(1)</script> & \"visitor\"";
  in.summary = {{"scenario", "approach_and_wave"}, {"seed", "7"}};
  in.expectations = {MakeExpectation("visitor tracked", "tracking_2d.clear.mota", ">=", 0.8, 0.9),
                     MakeExpectation("fast onset", "interest.mean_latency_s", "<=", 1.0, 2.5),
                     MakeExpectation("no latency", "interest.max_latency_s", "<", 1.0, {})};
  in.tables = {ReportTable{"Tracking <2D>", {"metric", "value"}, {{"MOTA", "0.900"}, {"IDSW"}}}};
  in.persons = {{1, "visitor (1)"}, {2, "passer-by (2)"}};
  for (int i = 0; i < 40; ++i) {
    ReportSample s;
    s.time_s = i * 0.1;
    if (i >= 10 && i < 30) s.intent_gt_ids = {1};
    if (i >= 14 && i < 30) s.interested_gt_id = 1;
    if (i >= 15) s.attended_gt_id = 1;
    if (i >= 36) s.attending_unmatched = true, s.attended_gt_id.reset();
    s.tracked_gt_ids = {1, 2};
    s.pan_deg = i < 20 ? std::optional<double>(i * 0.5) : std::nullopt;
    s.tilt_deg = -2.0 + 0.1 * i;
    in.samples.push_back(s);
  }
  in.key_frames = {KeyFrame{"onset <1>", 1.0, kPng}};
  return in;
}

TEST(ReportTest, ContainsTheExpectedElements) {
  const std::string html = BuildHtmlReport(Input());
  EXPECT_THAT(html, HasSubstr("<!DOCTYPE html>"));
  EXPECT_THAT(html, HasSubstr("<style>"));
  EXPECT_THAT(html, HasSubstr("class=\"timeline\""));
  EXPECT_THAT(html, HasSubstr("class=\"pan-tilt\""));
  EXPECT_THAT(html, HasSubstr("<polyline"));
  EXPECT_THAT(html, HasSubstr("visitor (1)"));
  EXPECT_THAT(html, HasSubstr("no person"));  // the lane for attention on no person
  EXPECT_THAT(html, HasSubstr("<tr class=\"pass\"><td class=\"result\">PASS</td>"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"fail\"><td class=\"result\">FAIL</td>"));
  EXPECT_THAT(html, HasSubstr("FAIL: 2 expectations of 3 failed"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">n/a</td>"));
  EXPECT_THAT(html, HasSubstr("<caption>Tracking &lt;2D&gt;</caption>"));
  EXPECT_THAT(html, HasSubstr(std::string("src=\"data:image/png;base64,") + kPngBase64 + "\""));
  EXPECT_THAT(html, HasSubstr("width=\"1\" height=\"1\""));
  EXPECT_THAT(html, HasSubstr("<figcaption>1.00 s, onset &lt;1&gt;</figcaption>"));
  EXPECT_THAT(html, HasSubstr("<div class=\"key-frame-grid\">"));  // two a row
  EXPECT_THAT(html, Not(HasSubstr("id=\"plan-view\"")));           // none given
  // Offline and script-free: no external references and no script element.
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("href=")));
  EXPECT_THAT(html, Not(HasSubstr("src=\"http")));
}

// The badge and the rows agree: a known failure is shown as one (not FAIL above a passing
// result), a report-only check never fails, and a badge is never green over a failure.
TEST(ReportTest, BadgeAndRowsAgreeOnKnownFailuresAndReportOnlyChecks) {
  ReportInput in;
  in.title = "known";
  Expectation known = MakeExpectation("a.yaml:3", "interest.f1", ">=", 0.9, 0.5);
  known.known_failure = "the cascade misses profile faces";
  Expectation report = MakeExpectation("a.yaml:4", "interest.precision", ">=", 0.9, 0.2);
  report.report_only = true;
  Expectation over = MakeExpectation("a.yaml:5", "centring.time_to_acquire_s", "<=", 2.5, 2.23);
  over.present = 4;
  over.runs = 5;
  in.expectations = {MakeExpectation("a.yaml:2", "interest.recall", ">=", 0.5, 0.6), known, report,
                     over};
  const Verdict v = VerdictOf(in.expectations);
  EXPECT_EQ(v.css, "known");
  EXPECT_EQ(v.failed, 0);
  EXPECT_EQ(v.known_failures, 1);
  EXPECT_EQ(v.report_only, 1);
  const std::string html = BuildHtmlReport(in);
  EXPECT_THAT(html, HasSubstr("<p class=\"verdict known\">PASS with 1 known failure: 2 of 3 "
                              "expectations met; the known failures do not fail the run; 1 "
                              "report-only check shown</p>"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"known\"><td class=\"result\">KNOWN FAILURE</td>"));
  EXPECT_THAT(html, HasSubstr("known failure: the cascade misses profile faces"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"report\"><td class=\"result\">REPORT</td>"));
  EXPECT_THAT(html, HasSubstr("median of 4 of 5 seeds (the others did not produce it)"));
  EXPECT_THAT(html, Not(HasSubstr("verdict pass")));
  // One ordinary failure makes the badge red whatever else holds.
  in.expectations.push_back(MakeExpectation("a.yaml:6", "interest.f1", ">=", 0.9, 0.1));
  EXPECT_EQ(VerdictOf(in.expectations).css, "fail");
  EXPECT_EQ(VerdictOf({}).css, "none");
}

TEST(ReportTest, HeadlineLinksAndPerRunPlots) {
  ReportInput in = Input();
  in.headline = {{"3D head centres (300 mm)", "IDF1", "0.930", "one id per person"},
                 {"2D head boxes (IoU 0.5)", "MOTA", "-0.810", "box fit more than tracking"}};
  in.tables.push_back(ReportTable{"Seeds", {"seed", "report"}, {{"1", "seed_1/report.html"}}});
  in.tables.back().link_column = 1;
  in.run_plots = {{"seed 1", "seed_1/report.html", in.samples}, {"seed 2", "", {}}};
  const std::string html = BuildHtmlReport(in);
  const auto headline = html.find("id=\"headline\"");
  ASSERT_NE(headline, std::string::npos);
  EXPECT_LT(headline, html.find("id=\"expectations\""));  // the headline comes first
  EXPECT_LT(html.find("3D head centres"), html.find("2D head boxes"));
  EXPECT_THAT(html, HasSubstr("<span class=\"figure-value\">-0.810</span>"));
  EXPECT_THAT(html, HasSubstr("box fit more than tracking"));
  EXPECT_THAT(html, HasSubstr("<td><a href=\"seed_1/report.html\">seed_1/report.html</a></td>"));
  EXPECT_THAT(html, HasSubstr("<h3>seed 1 <a href=\"seed_1/report.html\">(its report)</a></h3>"));
  // Two timelines: this run's and seed 1's; seed 2 says it has none.
  std::size_t timelines = 0;
  for (auto at = html.find("class=\"timeline\""); at != std::string::npos;
       at = html.find("class=\"timeline\"", at + 1)) {
    ++timelines;
  }
  EXPECT_EQ(timelines, 2u);
  EXPECT_THAT(html, HasSubstr("<h3>seed 2</h3>\n<p class=\"empty\">No time series was recorded."));
}

TEST(ReportTest, PlanViewCommandedAnglesAndKeyFramesOfSeveralRuns) {
  ReportInput in = Input();
  in.plan_view_png = kPng;
  for (std::size_t i = 10; i < in.samples.size(); ++i) {
    in.samples[i].commanded_pan_deg = 3.0;
    in.samples[i].bearing_pan_deg = 2.5;
  }
  std::string html = BuildHtmlReport(in);
  const auto plan = html.find("<section id=\"plan-view\">");
  ASSERT_NE(plan, std::string::npos);
  EXPECT_LT(plan, html.find("id=\"key-frames\""));
  EXPECT_THAT(html.substr(plan, 200), HasSubstr(std::string("base64,") + kPngBase64));
  EXPECT_THAT(html, HasSubstr("commanded (dotted)"));
  EXPECT_THAT(html, HasSubstr("bearing of the followed head (dashed)"));
  EXPECT_THAT(html, HasSubstr("stroke-dasharray=\"1.5 2.5\" points="));
  in.plan_view_png = {1, 2, 3};
  EXPECT_THROW(BuildHtmlReport(in), std::invalid_argument);
  in.plan_view_png.clear();
  in.samples[12].commanded_tilt_deg = std::nan("");
  EXPECT_THROW(BuildHtmlReport(in), std::invalid_argument);
  // A report over several runs without key frames of its own has no empty key-frame section.
  ReportInput seeds;
  seeds.title = "over seeds";
  seeds.run_plots = {{"seed 1", "seed_1/report.html", Input().samples}};
  html = BuildHtmlReport(seeds);
  EXPECT_THAT(html, Not(HasSubstr("id=\"key-frames\"")));
  EXPECT_THAT(html, Not(HasSubstr("No key frames")));
}

TEST(ReportTest, SummaryPageMarksCells) {
  SummaryPageInput page;
  page.title = "batch <1>";
  page.verdict_css = "fail";
  page.verdict_text = "FAIL: 1 of 2";
  ReportTable t{
      "Runs", {"scenario", "IDF1", "report"}, {{"a", "0.9", "a/report.html"}, {"b", "0.4", ""}}};
  t.link_column = 2;
  t.cell_classes = {{"", "better", ""}, {"", "worse"}};
  page.tables = {t};
  page.run_plots = {{"A", "", Input().samples}};
  const std::string html = BuildSummaryPage(page);
  EXPECT_THAT(html, HasSubstr("<h1>batch &lt;1&gt;</h1>"));
  EXPECT_THAT(html, HasSubstr("<p class=\"verdict fail\">FAIL: 1 of 2</p>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num better\">0.9</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num worse\">0.4</td>"));
  EXPECT_THAT(html, HasSubstr("<td><a href=\"a/report.html\">a/report.html</a></td>"));
  EXPECT_THAT(html, HasSubstr("class=\"timeline\""));
  EXPECT_THAT(html, Not(HasSubstr("Key frames")));
  page.run_plots[0].samples[3].time_s = 0;  // not increasing
  EXPECT_THROW(BuildSummaryPage(page), std::invalid_argument);
}

TEST(ReportTest, EscapesText) {
  const std::string html = BuildHtmlReport(Input());
  EXPECT_THAT(html,
              HasSubstr("<title>&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;visitor&quot;"
                        "</title>"));
  EXPECT_THAT(html, HasSubstr("<h1>&lt;script&gt;alert(1)&lt;/script&gt;"));
  EXPECT_EQ(EscapeHtml("a<b>&'\""), "a&lt;b&gt;&amp;&#39;&quot;");
}

TEST(ReportTest, IsDeterministicAndLocaleIndependent) {
  const std::string a = BuildHtmlReport(Input());
  EXPECT_EQ(a, BuildHtmlReport(Input()));
  // A locale with a decimal comma must not change the numbers, if the machine has one.
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr) {
    EXPECT_EQ(a, BuildHtmlReport(Input()));
    std::setlocale(LC_NUMERIC, "C");
  }
  EXPECT_EQ(FormatFixed(1.23456, 2), "1.23");
  EXPECT_EQ(FormatFixed(-0.0001, 3), "0.000");
  EXPECT_EQ(FormatFixed(-2.5, 1), "-2.5");
}

TEST(ReportTest, EmptyInputStillMakesAPage) {
  ReportInput in;
  in.title = "empty";
  const std::string html = BuildHtmlReport(in);
  EXPECT_THAT(html, HasSubstr("No time series was recorded."));
  EXPECT_THAT(html, HasSubstr("No pan/tilt angles were recorded."));
  EXPECT_THAT(html, HasSubstr("no expectations"));
}

TEST(ReportTest, RejectsBadInput) {
  ReportInput in = Input();
  in.key_frames[0].png = {1, 2, 3};
  try {
    BuildHtmlReport(in);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("key frame 0 (\"onset <1>\"): not PNG data"));
  }
  in = Input();
  in.samples[5].time_s = in.samples[4].time_s;
  try {
    BuildHtmlReport(in);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("report sample 5: time_s"));
  }
  try {
    MakeExpectation("odd", "x", "=>", 1.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expectation 'odd': comparison '=>' is not one of"));
  }
}

TEST(ReportTest, WritesAFile) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "heed_scoring_report_test.html";
  // Written as it is composed, the file is the page BuildHtmlReport returns: with this run's
  // plots, other runs' plots, the plan view and key frames, and over runs without key frames.
  ReportInput runs = Input();
  runs.plan_view_png = kPng;
  runs.run_plots = {{"seed 1", "seed_1/report.html", runs.samples}, {"seed 2", "", {}}};
  ReportInput over_seeds;
  over_seeds.run_plots = runs.run_plots;
  for (const ReportInput& in : {Input(), runs, over_seeds}) {
    WriteHtmlReport(in, path);
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), BuildHtmlReport(in));
  }
  std::filesystem::remove(path);
  // A bad input is refused before the file is opened.
  ReportInput bad = Input();
  bad.samples[3].time_s = bad.samples[2].time_s;
  EXPECT_THROW(WriteHtmlReport(bad, path), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
  try {
    WriteHtmlReport(Input(), "/nonexistent-dir/report.html");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir/report.html: cannot open for writing"));
  }
}

TEST(Base64Test, Rfc4648Vectors) {
  auto enc = [](const std::string& s) {
    return Base64Encode(std::vector<std::uint8_t>(s.begin(), s.end()));
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foob"), "Zm9vYg==");
  EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(kPng), kPngBase64);
  EXPECT_EQ(Base64Encode({0xff, 0xfe}), "//4=");
}

TEST(ReportTest, ResultTables) {
  TrackingMetrics t;
  t.clear.mota = 0.75;
  t.clear.per_gt = {ClearPerGt{1, 4, 4, 1.0, TrackedStatus::kMostlyTracked, 1, 0}};
  t.identity.per_gt = {IdentityPerGt{1, 4, 10, 3}};
  EXPECT_THAT(TrackingSummaryTable("2D", t).rows,
              testing::Contains(std::vector<std::string>{"MOTA", "0.750"}));
  const ReportTable per = TrackingPerPersonTable("2D per person", t);
  ASSERT_EQ(per.rows.size(), 1u);
  EXPECT_EQ(per.rows[0],
            (std::vector<std::string>{"1", "4", "4", "1.000", "MT", "1", "0", "10", "3"}));
  InterestMetrics im;
  im.intervals = {IntentInterval{2, 0, 3, 0.0, 1.0, std::nullopt}};
  EXPECT_EQ(IntentIntervalTable("intervals", im).rows[0].back(), "never attended");
  EXPECT_EQ(InterestSummaryTable("interest", im).rows[6],
            (std::vector<std::string>{"mean onset latency (s)", "n/a"}));
  CentringMetrics cm;
  cm.time_to_acquire_s = 1.25;
  EXPECT_THAT(CentringSummaryTable("centring", cm).rows,
              testing::Contains(std::vector<std::string>{"time to acquire (s)", "1.25"}));
}

TEST(JsonTest, ResultsSerialise) {
  ClearResult c;
  c.tp = 4;
  c.mota = 0.75;
  c.per_gt = {ClearPerGt{3, 4, 4, 1.0, TrackedStatus::kMostlyTracked, 1, 0}};
  const nlohmann::json jc = c;
  EXPECT_EQ(jc.at("tp"), 4);
  EXPECT_DOUBLE_EQ(jc.at("mota").get<double>(), 0.75);
  EXPECT_EQ(jc.at("per_gt").at(0).at("status"), "MT");

  TrackingMetrics t;
  t.hota.alphas = {0.05};
  t.hota.hota = {0.5};
  t.hota.hota_mean = 0.5;
  const nlohmann::json jt = t;
  EXPECT_DOUBLE_EQ(jt.at("hota").at("hota").get<double>(), 0.5);
  EXPECT_EQ(jt.at("hota").at("per_alpha").at("hota").size(), 1u);
  EXPECT_TRUE(jt.at("identity").contains("idf1"));

  InterestMetrics im;
  im.intervals = {IntentInterval{2, 0, 3, 0.0, 1.0, std::nullopt}};
  im.median_latency_s = 0.5;
  const nlohmann::json ji = im;
  EXPECT_TRUE(ji.at("mean_latency_s").is_null());
  EXPECT_DOUBLE_EQ(ji.at("median_latency_s").get<double>(), 0.5);
  EXPECT_TRUE(ji.at("intervals").at(0).at("latency_s").is_null());

  CentringMetrics cm;
  cm.acquired_gt_id = 2;
  const nlohmann::json jm = cm;
  EXPECT_EQ(jm.at("acquired_gt_id"), 2);
  EXPECT_TRUE(jm.at("time_to_acquire_s").is_null());

  const nlohmann::json je = MakeExpectation("e", "clear.mota", ">=", 0.5, 0.75);
  EXPECT_EQ(je.at("pass"), true);
  EXPECT_EQ(je.at("comparison"), ">=");
  const nlohmann::json jx = IdentityPerGt{1, 4, std::nullopt, 0};
  EXPECT_TRUE(jx.at("tracker_id").is_null());
}

}  // namespace report_test
}  // namespace heed::scoring
