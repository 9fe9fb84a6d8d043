// heed batch's summary.html (batch.h).

#include <filesystem>

#include "heed/app/batch.h"
#include "heed/app/run_summary.h"
#include "heed/scoring/policy.h"
#include "heed/scoring/report.h"

namespace heed::app {

namespace fs = std::filesystem;

namespace {

struct Column {
  const char* label;
  const char* path;
  int decimals;
};

// Head centres (3D, 300 mm) first, as the run reports' headline; then boxes (2D, IoU 0.5).
constexpr Column kColumns[] = {{"3D IDF1", "tracking_3d.identity.idf1", 3},
                               {"3D MOTA", "tracking_3d.clear.mota", 3},
                               {"interest F1", "interest.f1", 3},
                               {"latency s", "interest.median_latency_s", 2},
                               {"centred", "centring.followed_centred_fraction", 2},
                               {"2D MOTA", "tracking.clear.mota", 3},
                               {"2D IDF1", "tracking.identity.idf1", 3},
                               {"x realtime", "timing.realtime_factor", 1}};

}  // namespace

std::string RelativeLink(const std::string& to, const std::string& from) {
  const fs::path a = fs::absolute(to).lexically_normal();
  const fs::path b = fs::absolute(from).lexically_normal();
  return a.lexically_relative(b).generic_string();
}

void WriteSummaryHtml(const std::vector<BatchRow>& rows, const std::string& out_dir) {
  scoring::SummaryPageInput page;
  page.title = "heed batch: " + std::to_string(rows.size()) + (rows.size() == 1 ? " run" : " runs");
  const BatchCounts c = CountBatch(rows);
  page.verdict_css = c.errors > 0 || c.failed > 0 ? "fail" : rows.empty() ? "none" : "pass";
  page.verdict_text = (c.errors > 0 || c.failed > 0 ? "FAIL: " : "PASS: ") +
                      std::to_string(c.passed) + " of " + std::to_string(rows.size()) +
                      (rows.size() == 1 ? " run" : " runs") + " met their expectations";
  if (c.failed > 0) page.verdict_text += ", " + std::to_string(c.failed) + " failed";
  if (c.errors > 0) page.verdict_text += ", " + std::to_string(c.errors) + " stopped with an error";
  page.summary = {{"folder", out_dir},
                  {"metrics",
                   "each run's own (the median over its seeds when it has several); "
                   "docs/metrics.md defines them"}};
  scoring::ReportTable t;
  t.title = "Runs";
  t.note =
      "3D: head centres within 300 mm; 2D: head boxes at IoU 0.5; latency: median intent "
      "onset to attention";
  t.header = {"scenario", "seed", "profile", "result"};
  for (const Column& col : kColumns) t.header.push_back(col.label);
  t.header.push_back("report");
  t.link_column = static_cast<int>(t.header.size()) - 1;
  for (const BatchRow& r : rows) {
    std::vector<std::string> row = {fs::path(r.scenario).stem().string(),
                                    r.seed.empty() ? "-" : r.seed,
                                    r.profile.empty() ? "-" : r.profile};
    const std::string result = r.exit_code == 0   ? "pass"
                               : r.exit_code == 1 ? "FAIL"
                               : r.exit_code == 2 ? "bad input"
                                                  : "error";
    row.push_back(result);
    for (const Column& col : kColumns)
      row.push_back(scoring::MetricCell(r.metrics, col.path, col.decimals));
    const fs::path report = fs::path(r.out_dir) / "report.html";
    row.push_back(r.metrics.is_null() ? "" : RelativeLink(report.string(), out_dir));
    std::vector<std::string> classes(row.size());
    classes[3] = r.exit_code == 0 ? "pass" : "fail";
    t.rows.push_back(std::move(row));
    t.cell_classes.push_back(std::move(classes));
  }
  page.tables = {t};
  scoring::WriteSummaryPage(page, fs::path(out_dir) / "summary.html");
}

}  // namespace heed::app
