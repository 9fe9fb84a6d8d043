// heed compare (compare.h).

#include "heed/app/compare.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "heed/app/batch.h"
#include "heed/common/checked_number.h"
#include "heed/io/json.h"
#include "heed/scoring/policy.h"
#include "heed/scoring/report.h"

namespace heed::app {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxPlottedPairs = 6;  ///< batches: timelines of this many differing pairs

struct Figure {
  const char* label;
  const char* path;
  int decimals;
  int better;  ///< +1 higher is better, -1 lower is better, 0 neither
};

constexpr Figure kFigures[] = {
    {"3D IDF1 (head centres)", "tracking_3d.identity.idf1", 3, +1},
    {"3D MOTA", "tracking_3d.clear.mota", 3, +1},
    {"3D HOTA", "tracking_3d.hota.hota", 3, +1},
    {"3D id switches", "tracking_3d.clear.idsw", 0, -1},
    {"3D fragmentations", "tracking_3d.clear.frag", 0, -1},
    {"interest F1", "interest.f1", 3, +1},
    {"interest precision", "interest.precision", 3, +1},
    {"interest recall", "interest.recall", 3, +1},
    {"onset latency, median (s)", "interest.median_latency_s", 2, -1},
    {"attention without intent (s)", "interest.attention_without_intent_s", 2, -1},
    {"attention on nobody (s)", "interest.attention_unmatched_s", 2, -1},
    {"engagement F1", "engagement.f1", 3, +1},
    {"centred while followed", "centring.followed_centred_fraction", 3, +1},
    {"group framed", "centring.group_framed_fraction", 3, +1},
    {"pan lag, median (deg)", "following.pan_lag_median_deg", 1, -1},
    {"2D MOTA (head boxes)", "tracking.clear.mota", 3, +1},
    {"2D IDF1", "tracking.identity.idf1", 3, +1},
    {"2D HOTA", "tracking.hota.hota", 3, +1},
    {"frames", "frames", 0, 0},
    {"x realtime (this machine, never marked)", "timing.realtime_factor", 1, 0},
};

std::string KindOf(const std::string& dir) {
  if (fs::exists(fs::path(dir) / "summary.json")) return "batch";
  if (fs::exists(fs::path(dir) / "metrics.json")) return "run";
  throw std::invalid_argument(dir + ": neither a run (metrics.json, heed run) nor a batch " +
                              "(summary.json, heed batch)");
}

std::string Format(const std::optional<double>& v, int decimals) {
  return v ? scoring::FormatFixed(*v, decimals) : "-";
}

// How B's cell is marked against A's: "" equal, "better", "worse", "differs".
std::string Mark(const std::optional<double>& a, const std::optional<double>& b, int decimals,
                 int better) {
  if (Format(a, decimals) == Format(b, decimals)) return "";
  if (!a || !b || better == 0) return "differs";
  return (*b - *a) * better > 0 ? "better" : "worse";
}

std::string RunResultText(const nlohmann::json& metrics) {
  if (!metrics.is_object() || !metrics.contains("pass")) return "-";
  return metrics["pass"].get<bool>() ? "pass" : "FAIL";
}

// A run's timeline.jsonl as report samples (intent, detected interest, pan/tilt), spilled as
// they are read to `spill_path` (removed with the last owner of the spill), so a comparison of
// runs of any length holds none of their frames.
std::shared_ptr<const scoring::SampleSpill> ReadTimeline(const fs::path& path, std::set<int>* ids,
                                                         const fs::path& spill_path) {
  auto samples = std::make_shared<scoring::SampleSpill>(spill_path.string());
  std::optional<double> last_time_s;
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const nlohmann::json j = io::ParseJson(line, path.string() + ":" + std::to_string(n));
    scoring::ReportSample s;
    s.time_s = j.value("t_s", 0.0);
    if (last_time_s && !(s.time_s > *last_time_s)) continue;
    const nlohmann::json intent = j.value("intent", nlohmann::json::object());
    for (const auto& [id, on] : intent.items()) {
      const std::optional<int> parsed = ParseIntegerIn<int>(id, 0);
      if (!parsed) {
        throw std::invalid_argument(path.string() + ":" + std::to_string(n) + ": intent: '" + id +
                                    "' is not a person id");
      }
      const int k = *parsed;
      ids->insert(k);
      if (on.is_boolean() && on.get<bool>()) s.intent_gt_ids.push_back(k);
    }
    if (j.contains("interested_gt_id") && j["interested_gt_id"].is_number_integer()) {
      s.interested_gt_id = j["interested_gt_id"].get<int>();
    } else if (j.contains("interested_id") && !j["interested_id"].is_null()) {
      s.interest_unmatched = true;
    }
    if (j.contains("pan_rad") && j["pan_rad"].is_number()) {
      s.pan_deg = j["pan_rad"].get<double>() * 180.0 / kPi;
    }
    if (j.contains("tilt_rad") && j["tilt_rad"].is_number()) {
      s.tilt_deg = j["tilt_rad"].get<double>() * 180.0 / kPi;
    }
    samples->Add(s);
    last_time_s = s.time_s;
  }
  return samples;
}

// The timelines of a run folder: its own, or each seed's (seed_N/) when it has several.
void AddRunPlots(const std::string& tag, const std::string& dir, const nlohmann::json& metrics,
                 const std::string& out_dir, std::set<int>* ids,
                 std::vector<scoring::ReportRunPlot>* plots) {
  std::vector<std::pair<std::string, fs::path>> runs;
  if (metrics.contains("seeds") && metrics["seeds"].is_array()) {
    for (const nlohmann::json& seed : metrics["seeds"]) {
      const std::string name = "seed_" + seed.dump();
      runs.push_back({"seed " + seed.dump(), fs::path(dir) / name});
    }
  } else {
    runs.push_back({"", fs::path(dir)});
  }
  for (const auto& [title, run] : runs) {
    if (!fs::exists(run / "timeline.jsonl")) continue;
    const fs::path spill =
        fs::path(out_dir) / (".timeline_" + std::to_string(plots->size()) + ".spill");
    plots->push_back({tag + (title.empty() ? "" : ", " + title) + ": " + run.string(),
                      RelativeLink((run / "report.html").string(), out_dir),
                      {},
                      ReadTimeline(run / "timeline.jsonl", ids, spill)});
  }
}

CompareResult CompareRuns(const CompareOptions& o, scoring::SummaryPageInput* page) {
  const nlohmann::json a = io::ReadJsonFile((fs::path(o.a) / "metrics.json").string());
  const nlohmann::json b = io::ReadJsonFile((fs::path(o.b) / "metrics.json").string());
  CompareResult r;
  r.kind = "runs";
  scoring::ReportTable t;
  t.title = "Metrics, A beside B";
  t.note =
      "B's cell green where B is better, red where worse, yellow where it differs in a "
      "figure with no better side (docs/metrics.md defines each)";
  t.header = {"metric", "A", "B", "B - A"};
  const auto add = [&](const std::string& label, const std::string& va, const std::string& vb,
                       const std::string& delta, const std::string& mark) {
    t.rows.push_back({label, va, vb, delta});
    t.cell_classes.push_back({"", "", mark, mark});
    ++r.compared;
    if (!mark.empty()) ++r.different;
  };
  const std::string ra = RunResultText(a), rb = RunResultText(b);
  add("result", ra, rb, "", ra == rb ? "" : rb == "pass" ? "better" : "worse");
  for (const Figure& f : kFigures) {
    const std::optional<double> va = scoring::MetricAt(a, f.path),
                                vb = scoring::MetricAt(b, f.path);
    // Timing is the machine's, not the tracker's: shown, never marked.
    const bool timing = std::string(f.path).rfind("timing.", 0) == 0;
    const std::string mark = timing ? "" : Mark(va, vb, f.decimals, f.better);
    std::string delta;
    if (va && vb && !mark.empty()) {
      delta = (*vb >= *va ? "+" : "") + scoring::FormatFixed(*vb - *va, f.decimals);
    }
    add(f.label, Format(va, f.decimals), Format(vb, f.decimals), delta, mark);
  }
  page->tables.push_back(t);
  std::set<int> ids;
  AddRunPlots("A", o.a, a, o.out_dir, &ids, &page->run_plots);
  AddRunPlots("B", o.b, b, o.out_dir, &ids, &page->run_plots);
  for (int id : ids) page->persons.push_back({id, "person " + std::to_string(id)});
  page->plots_title = "Intent and attention, pan and tilt: A, then B";
  return r;
}

CompareResult CompareBatches(const CompareOptions& o, scoring::SummaryPageInput* page) {
  const std::vector<BatchRow> a = ReadSummaryJson((fs::path(o.a) / "summary.json").string());
  const std::vector<BatchRow> b = ReadSummaryJson((fs::path(o.b) / "summary.json").string());
  using Key = std::tuple<std::string, std::string, std::string>;
  std::vector<Key> keys;
  std::map<Key, std::pair<const BatchRow*, const BatchRow*>> pairs;
  for (const BatchRow& x : a) {
    const Key k{fs::path(x.scenario).stem().string(), x.seed, x.profile};
    if (!pairs.count(k)) keys.push_back(k);
    pairs[k].first = &x;
  }
  for (const BatchRow& x : b) {
    const Key k{fs::path(x.scenario).stem().string(), x.seed, x.profile};
    if (!pairs.count(k)) keys.push_back(k);
    pairs[k].second = &x;
  }
  static const Figure kShown[] = {kFigures[0], kFigures[5], kFigures[8], kFigures[14]};
  CompareResult r;
  r.kind = "batches";
  std::vector<std::pair<const BatchRow*, const BatchRow*>> differing;
  scoring::ReportTable t;
  t.title = "Runs, A beside B";
  t.note =
      "paired by scenario, seed and profile; B's cells green where better, red where "
      "worse, yellow where different or missing";
  t.header = {"scenario", "seed", "profile", "result A", "result B"};
  for (const Figure& f : kShown) {
    t.header.push_back(std::string(f.label) + " A");
    t.header.push_back(std::string(f.label) + " B");
  }
  for (const Key& k : keys) {
    const auto [x, y] = pairs[k];
    const auto result = [](const BatchRow* row) {
      return row == nullptr ? std::string("-") : row->exit_code == 0 ? "pass" : "FAIL";
    };
    std::vector<std::string> row = {std::get<0>(k), std::get<1>(k).empty() ? "-" : std::get<1>(k),
                                    std::get<2>(k).empty() ? "-" : std::get<2>(k), result(x),
                                    result(y)};
    std::vector<std::string> cls(row.size());
    if (row[3] != row[4])
      cls[4] = (y == nullptr || x == nullptr) ? "differs" : row[4] == "pass" ? "better" : "worse";
    bool differs = !cls[4].empty();
    for (const Figure& f : kShown) {
      const auto va = x ? scoring::MetricAt(x->metrics, f.path) : std::nullopt;
      const auto vb = y ? scoring::MetricAt(y->metrics, f.path) : std::nullopt;
      row.push_back(Format(va, f.decimals));
      row.push_back(Format(vb, f.decimals));
      cls.push_back("");
      cls.push_back(Mark(va, vb, f.decimals, f.better));
      differs = differs || !cls.back().empty();
    }
    t.rows.push_back(row);
    t.cell_classes.push_back(cls);
    ++r.compared;
    if (differs) ++r.different;
    if (differs && x != nullptr && y != nullptr) differing.push_back({x, y});
  }
  page->tables.push_back(t);
  // The timelines of the first pairs that differ, A above B.
  std::set<int> ids;
  for (std::size_t k = 0; k < differing.size() && k < kMaxPlottedPairs; ++k) {
    const auto [x, y] = differing[k];
    const std::string name =
        fs::path(x->scenario).stem().string() + (x->seed.empty() ? "" : " seed " + x->seed);
    AddRunPlots("A " + name, x->out_dir, x->metrics, o.out_dir, &ids, &page->run_plots);
    AddRunPlots("B " + name, y->out_dir, y->metrics, o.out_dir, &ids, &page->run_plots);
  }
  for (int id : ids) page->persons.push_back({id, "person " + std::to_string(id)});
  page->plots_title = "Intent and attention, pan and tilt, of the runs that differ";
  if (differing.size() > kMaxPlottedPairs) {
    page->plots_note = "the first " + std::to_string(kMaxPlottedPairs) + " of " +
                       std::to_string(differing.size()) + " pairs that differ";
  }
  return r;
}

}  // namespace

CompareResult CompareOutputs(const CompareOptions& o) {
  const std::string ka = KindOf(o.a), kb = KindOf(o.b);
  if (ka != kb) {
    throw std::invalid_argument(o.a + " is a " + ka + " and " + o.b + " a " + kb +
                                ": compare two runs or two batches");
  }
  fs::create_directories(o.out_dir);
  scoring::SummaryPageInput page;
  page.title = "heed compare: A " + o.a + ", B " + o.b;
  page.summary = {{"A", o.a}, {"B", o.b}};
  CompareResult r = ka == "run" ? CompareRuns(o, &page) : CompareBatches(o, &page);
  page.verdict_css = r.different == 0 ? "pass" : "known";
  page.verdict_text = r.different == 0
                          ? "the same: " + std::to_string(r.compared) + " " +
                                (ka == "run" ? "figures" : "runs") + " compared"
                          : std::to_string(r.different) + " of " + std::to_string(r.compared) +
                                (ka == "run" ? " figures" : " runs") + " differ";
  r.html = (fs::path(o.out_dir) / "compare.html").string();
  scoring::WriteSummaryPage(page, r.html);
  std::ostringstream text;
  text << "compared two " << r.kind << ": " << page.verdict_text << "\n";
  for (const scoring::ReportTable& t : page.tables) {
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      bool marked = false;
      for (const std::string& c : t.cell_classes[i]) marked = marked || !c.empty();
      if (!marked) continue;
      text << " ";
      for (const std::string& cell : t.rows[i]) text << " " << cell;
      text << "\n";
    }
  }
  text << "side by side in " << r.html << "\n";
  r.text = text.str();
  return r;
}

}  // namespace heed::app
