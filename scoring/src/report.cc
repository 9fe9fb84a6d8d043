#include "heed/scoring/report.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace heed::scoring {
namespace {

// SVG geometry (user units; the SVG scales to the page width).
constexpr double kSvgWidth = 1000.0;
constexpr double kPlotLeft = 130.0;
constexpr double kPlotRight = 20.0;
constexpr double kPlotWidth = kSvgWidth - kPlotLeft - kPlotRight;
constexpr double kLaneHeight = 58.0;

// Colours (also used by the legend and the CSS).
constexpr const char* kIntentColour = "#2e7d32";
constexpr const char* kInterestColour = "#ef6c00";
constexpr const char* kAttendedColour = "#1565c0";
constexpr const char* kTrackedColour = "#9e9e9e";
constexpr const char* kPanColour = "#1565c0";
constexpr const char* kTiltColour = "#c62828";

constexpr const char* kCss = R"css(
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", "Segoe UI", Roboto, Helvetica, Arial, sans-serif; margin: 0;
  background: #f5f6f8; color: #1f2328; font-size: 15px; line-height: 1.45; }
main { max-width: 1100px; margin: 0 auto; padding: 24px 28px 48px; }
h1 { font-size: 26px; margin: 0 0 6px; word-wrap: break-word; }
h2 { font-size: 19px; margin: 14px 0 10px; border-bottom: 1px solid #d0d7de; padding-bottom: 4px; }
section { background: #fff; border: 1px solid #d0d7de; border-radius: 8px; padding: 4px 18px 16px;
  margin-top: 18px; }
.verdict { display: inline-block; font-weight: bold; padding: 4px 12px; border-radius: 14px;
  margin: 6px 0 10px; }
.verdict.pass { background: #dafbe1; color: #116329; border: 1px solid #4ac26b; }
.verdict.fail { background: #ffebe9; color: #a40e26; border: 1px solid #ff8182; }
.verdict.none { background: #eaeef2; color: #424a53; border: 1px solid #afb8c1; }
.verdict.known { background: #fff8c5; color: #7d4e00; border: 1px solid #d4a72c; }
p.verdict-why { margin: 0 0 8px; color: #57606a; font-size: 13px; }
.headline { display: flex; flex-wrap: wrap; gap: 8px 28px; }
.figure-group { min-width: 240px; flex: 1 1 240px; }
.figure-group h3 { font-size: 14px; margin: 8px 0 4px; color: #57606a; text-transform: uppercase;
  letter-spacing: 0.04em; }
.figure { margin: 4px 0 8px; }
.figure-value { font-size: 20px; font-weight: bold; font-variant-numeric: tabular-nums; }
.figure-label { font-weight: bold; }
.figure-meaning { font-size: 13px; color: #57606a; }
.figure-spread { font-size: 13px; color: #24292f; font-variant-numeric: tabular-nums; }
.table-wrap { max-width: 100%; overflow-x: auto; }
span.note { font-weight: normal; font-size: 13px; color: #57606a; }
tr.known td { background: #fffbe6; }
tr.known td.result { color: #7d4e00; }
tr.report td { background: #f6f8fa; }
tr.report td.result { color: #424a53; }
.run-plots svg { margin-bottom: 6px; }
dl.summary { display: grid; grid-template-columns: max-content 1fr; gap: 2px 16px; margin: 6px 0; }
dl.summary dt { font-weight: bold; color: #57606a; }
dl.summary dd { margin: 0; }
table { border-collapse: collapse; margin: 10px 0 14px; font-size: 14px; }
caption { text-align: left; font-weight: bold; padding: 4px 0; }
table.metrics { min-width: 260px; }
th, td { border: 1px solid #d0d7de; padding: 4px 10px; text-align: left; }
th { background: #f0f2f4; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.pass td { background: #eefbf1; }
tr.fail td { background: #fff0ee; }
td.result { font-weight: bold; }
tr.pass td.result { color: #116329; }
tr.fail td.result { color: #a40e26; }
.metrics-grid { display: flex; flex-wrap: wrap; gap: 0 28px; align-items: flex-start; }
svg { width: 100%; height: auto; display: block; }
svg text { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; font-size: 12px; fill: #1f2328; }
svg .axis { stroke: #57606a; stroke-width: 1; }
svg .grid { stroke: #e1e4e8; stroke-width: 1; }
figure { margin: 8px 0 16px; display: inline-block; vertical-align: top; max-width: 100%; }
figure img { max-width: 100%; height: auto; border: 1px solid #d0d7de; image-rendering: auto; }
figcaption { font-size: 13px; color: #424a53; margin-top: 4px; }
p.empty { color: #57606a; font-style: italic; }
td.better { background: #dafbe1; }
td.worse { background: #ffebe9; }
td.differs { background: #fff8c5; }
td.pass { color: #116329; font-weight: bold; }
td.fail { color: #a40e26; font-weight: bold; }
td.known { color: #7d4e00; font-weight: bold; }
p.note { color: #57606a; font-size: 13px; }
.key-frame-grid { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 0 16px; }
.key-frame-grid figure { display: block; margin: 8px 0; }
.key-frame-grid figure img { width: 100%; }
)css";

struct Ticks {
  double lo = 0.0;
  double hi = 1.0;
  double step = 1.0;
  int decimals = 0;
};

// Ticks at 1, 2 or 5 times a power of ten covering [lo, hi] with about `target` intervals.
Ticks NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / target;
  const double exponent = std::floor(std::log10(raw));
  const double magnitude = std::pow(10.0, exponent);
  const double norm = raw / magnitude;
  const double unit = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  Ticks t;
  t.step = unit * magnitude;
  t.lo = std::floor(lo / t.step + 1e-9) * t.step;
  t.hi = std::ceil(hi / t.step - 1e-9) * t.step;
  t.decimals = static_cast<int>(std::max(0.0, -(exponent + (unit == 10.0 ? 1.0 : 0.0))));
  return t;
}

std::string Num(double v) { return FormatFixed(v, 1); }  // SVG coordinates

std::string Opt(const std::optional<double>& v, int decimals) {
  return v.has_value() ? FormatFixed(*v, decimals) : "n/a";
}

std::string OptInt(const std::optional<int>& v) {
  return v.has_value() ? std::to_string(*v) : "n/a";
}

bool IsNumericCell(const std::string& s) {
  if (s.empty() || s == "n/a") return s == "n/a";
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// A run's samples, held (a vector) or spilled (SampleSpill): the plots read them in order, pass
// after pass, never by index, so a spilled run's are never all in memory.
struct Series {
  const std::vector<ReportSample>* memory = nullptr;
  const SampleSpill* spill = nullptr;
  size_t size() const { return spill != nullptr ? spill->size() : memory->size(); }
  bool empty() const { return size() == 0; }
  template <typename F>
  void ForEach(F&& f) const {
    if (spill != nullptr) {
      spill->ForEach(f);
    } else {
      for (const ReportSample& s : *memory) f(s);
    }
  }
};

Series SeriesOf(const std::vector<ReportSample>& samples,
                const std::shared_ptr<const SampleSpill>& spill) {
  return spill != nullptr ? Series{nullptr, spill.get()} : Series{&samples, nullptr};
}
Series SeriesOf(const ReportInput& in) { return SeriesOf(in.samples, in.sample_spill); }
Series SeriesOf(const ReportRunPlot& r) { return SeriesOf(r.samples, r.sample_spill); }

void ValidateSeries(const Series& series) {
  size_t i = 0;
  double previous_t_s = 0.0;
  series.ForEach([&](const ReportSample& s) {
    const std::string where = "report sample " + std::to_string(i);
    if (!std::isfinite(s.time_s)) throw std::invalid_argument(where + ": time_s is not finite");
    if (i > 0 && !(s.time_s > previous_t_s)) {
      throw std::invalid_argument(where + ": time_s = " + std::to_string(s.time_s) +
                                  " is not after the previous sample's");
    }
    for (const auto& v : {s.pan_deg, s.tilt_deg, s.bearing_pan_deg, s.bearing_tilt_deg,
                          s.commanded_pan_deg, s.commanded_tilt_deg}) {
      if (v && !std::isfinite(*v)) throw std::invalid_argument(where + ": an angle is not finite");
    }
    previous_t_s = s.time_s;
    ++i;
  });
}

void ValidateInput(const ReportInput& in) {
  ValidateSeries(SeriesOf(in));
  static constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                                '\r', '\n', 0x1a, '\n'};
  const auto is_png = [](const std::vector<std::uint8_t>& png) {
    return png.size() >= 24 &&
           std::equal(kPngSignature.begin(), kPngSignature.end(), png.begin()) &&
           std::string(png.begin() + 12, png.begin() + 16) == "IHDR";
  };
  for (size_t i = 0; i < in.key_frames.size(); ++i) {
    if (!is_png(in.key_frames[i].png)) {
      throw std::invalid_argument("key frame " + std::to_string(i) + " (\"" +
                                  in.key_frames[i].caption + "\"): not PNG data");
    }
  }
  if (!in.plan_view_png.empty() && !is_png(in.plan_view_png)) {
    throw std::invalid_argument("plan view: not PNG data");
  }
}

std::uint32_t BigEndian32(const std::vector<std::uint8_t>& b, size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

// ---- timeline ----

struct Lane {
  std::optional<int> gt_id;  // empty: the "no person" lane
  std::string label;
};

std::vector<Lane> Lanes(const std::vector<ReportPerson>& persons, const Series& series) {
  std::vector<Lane> lanes;
  for (const ReportPerson& p : persons) lanes.push_back({p.gt_id, p.label});
  std::set<int> ids;
  bool any_unmatched = false;
  series.ForEach([&](const ReportSample& s) {
    any_unmatched = any_unmatched || s.interest_unmatched || s.attending_unmatched;
    if (!persons.empty()) return;
    ids.insert(s.intent_gt_ids.begin(), s.intent_gt_ids.end());
    ids.insert(s.tracked_gt_ids.begin(), s.tracked_gt_ids.end());
    if (s.interested_gt_id) ids.insert(*s.interested_gt_id);
    if (s.attended_gt_id) ids.insert(*s.attended_gt_id);
  });
  for (int id : ids) lanes.push_back({id, "person " + std::to_string(id)});
  if (any_unmatched) lanes.push_back({std::nullopt, "no person"});
  return lanes;
}

bool Has(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// A sample ends at the next sample's time; the last lasts as long as the one before it (1 s
// when it is alone).
struct TimeAxis {
  double t0 = 0.0;
  double t1 = 1.0;  ///< the last sample's end
  Ticks ticks;
  double X(double t) const { return kPlotLeft + (t - t0) / (t1 - t0) * kPlotWidth; }
};

TimeAxis MakeTimeAxis(const Series& series) {
  size_t n = 0;
  double first = 0.0, last = 0.0, before_last = 0.0;
  series.ForEach([&](const ReportSample& s) {
    if (n == 0) first = s.time_s;
    before_last = last;
    last = s.time_s;
    ++n;
  });
  TimeAxis a;
  a.t0 = first;
  a.t1 = n >= 2 ? last + (last - before_last) : last + 1.0;
  a.ticks = NiceTicks(a.t0, a.t1, 10);
  return a;
}

void DrawTimeTicks(std::ostream& o, const TimeAxis& a, double top, double bottom) {
  for (int k = 0;; ++k) {
    const double t = a.ticks.lo + k * a.ticks.step;
    if (t > a.t1 + 1e-9 * a.ticks.step) break;
    if (t < a.t0 - 1e-9 * a.ticks.step) continue;
    const double x = a.X(t);
    o << "<line class=\"grid\" x1=\"" << Num(x) << "\" y1=\"" << Num(top) << "\" x2=\"" << Num(x)
      << "\" y2=\"" << Num(bottom) << "\"/>\n";
    o << "<text x=\"" << Num(x) << "\" y=\"" << Num(bottom + 16) << "\" text-anchor=\"middle\">"
      << FormatFixed(t, a.ticks.decimals) << "</text>\n";
  }
  o << "<line class=\"axis\" x1=\"" << Num(kPlotLeft) << "\" y1=\"" << Num(bottom) << "\" x2=\""
    << Num(kPlotLeft + kPlotWidth) << "\" y2=\"" << Num(bottom) << "\"/>\n";
  o << "<text x=\"" << Num(kPlotLeft + kPlotWidth / 2) << "\" y=\"" << Num(bottom + 34)
    << "\" text-anchor=\"middle\">time (s)</text>\n";
}

void LegendItem(std::ostream& o, double x, double y, const char* colour, const char* text) {
  o << "<rect x=\"" << Num(x) << "\" y=\"" << Num(y - 10) << "\" width=\"14\" height=\"10\" fill=\""
    << colour << "\"/><text x=\"" << Num(x + 19) << "\" y=\"" << Num(y) << "\">" << text
    << "</text>\n";
}

// One bar per maximal run of samples for which `on(sample)` holds: from the run's first sample
// to the end of its last (the next sample's time, or the axis' end).
template <typename Pred>
void DrawRuns(std::ostream& o, const Series& series, const TimeAxis& axis, double y, double h,
              const char* colour, const char* what, Pred on) {
  std::optional<double> start;
  const auto bar = [&](double from, double to) {
    const double x0 = axis.X(from);
    const double x1 = axis.X(to);
    o << "<rect x=\"" << Num(x0) << "\" y=\"" << Num(y) << "\" width=\""
      << Num(std::max(0.5, x1 - x0)) << "\" height=\"" << Num(h) << "\" fill=\"" << colour
      << "\"><title>" << what << " " << FormatFixed(from, 2) << " - " << FormatFixed(to, 2)
      << " s</title></rect>\n";
  };
  series.ForEach([&](const ReportSample& s) {
    const bool is_on = on(s);
    if (start && !is_on) {
      bar(*start, s.time_s);
      start.reset();
    } else if (!start && is_on) {
      start = s.time_s;
    }
  });
  if (start) bar(*start, axis.t1);
}

void TimelineSvg(std::ostream& o, const std::vector<ReportPerson>& persons, const Series& s) {
  const std::vector<Lane> lanes = Lanes(persons, s);
  const TimeAxis axis = MakeTimeAxis(s);
  const double top = 34.0;
  const double bottom = top + kLaneHeight * lanes.size();
  const double height = bottom + 44.0;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"timeline\" viewBox=\"0 0 "
    << Num(kSvgWidth) << " " << Num(height)
    << "\" role=\"img\" aria-label=\"intent and attention timeline\">\n";
  LegendItem(o, kPlotLeft, 16, kIntentColour, "ground-truth intent");
  LegendItem(o, kPlotLeft + 185, 16, kInterestColour, "detected interest");
  LegendItem(o, kPlotLeft + 355, 16, kAttendedColour, "attended (pan/tilt target)");
  LegendItem(o, kPlotLeft + 580, 16, kTrackedColour, "tracked (matched head)");
  for (size_t l = 0; l < lanes.size(); ++l) {
    const double y = top + kLaneHeight * l;
    o << "<rect x=\"" << Num(kPlotLeft) << "\" y=\"" << Num(y) << "\" width=\"" << Num(kPlotWidth)
      << "\" height=\"" << Num(kLaneHeight) << "\" fill=\"" << (l % 2 == 0 ? "#f6f8fa" : "#ffffff")
      << "\"/>\n";
    o << "<text x=\"" << Num(kPlotLeft - 8) << "\" y=\"" << Num(y + kLaneHeight / 2 + 4)
      << "\" text-anchor=\"end\">" << EscapeHtml(lanes[l].label) << "</text>\n";
  }
  DrawTimeTicks(o, axis, top, bottom);
  for (size_t l = 0; l < lanes.size(); ++l) {
    const double y = top + kLaneHeight * l;
    if (lanes[l].gt_id.has_value()) {
      const int id = *lanes[l].gt_id;
      DrawRuns(o, s, axis, y + 5, 12, kIntentColour, "intent",
               [&](const ReportSample& r) { return Has(r.intent_gt_ids, id); });
      DrawRuns(o, s, axis, y + 19, 12, kInterestColour, "interest",
               [&](const ReportSample& r) { return r.interested_gt_id == id; });
      DrawRuns(o, s, axis, y + 33, 12, kAttendedColour, "attended",
               [&](const ReportSample& r) { return r.attended_gt_id == id; });
      DrawRuns(o, s, axis, y + 48, 5, kTrackedColour, "tracked",
               [&](const ReportSample& r) { return Has(r.tracked_gt_ids, id); });
    } else {
      DrawRuns(o, s, axis, y + 19, 12, kInterestColour, "interest on no person",
               [&](const ReportSample& r) { return r.interest_unmatched; });
      DrawRuns(o, s, axis, y + 33, 12, kAttendedColour, "attending no person",
               [&](const ReportSample& r) { return r.attending_unmatched; });
    }
  }
  o << "</svg>\n";
}

// ---- pan/tilt ----

void PanTiltSvg(std::ostream& o, const Series& s) {
  double lo = 0.0;
  double hi = 0.0;
  bool any_bearing = false, any_command = false;
  s.ForEach([&](const ReportSample& r) {
    any_bearing = any_bearing || r.bearing_pan_deg || r.bearing_tilt_deg;
    any_command = any_command || r.commanded_pan_deg || r.commanded_tilt_deg;
    for (const auto& v : {r.pan_deg, r.tilt_deg, r.bearing_pan_deg, r.bearing_tilt_deg,
                          r.commanded_pan_deg, r.commanded_tilt_deg}) {
      if (!v) continue;
      lo = std::min(lo, *v);
      hi = std::max(hi, *v);
    }
  });
  const Ticks yt = NiceTicks(lo, hi, 6);
  const TimeAxis axis = MakeTimeAxis(s);
  const double top = 34.0;
  const double bottom = 294.0;
  auto Y = [&](double deg) { return bottom - (deg - yt.lo) / (yt.hi - yt.lo) * (bottom - top); };
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"pan-tilt\" viewBox=\"0 0 "
    << Num(kSvgWidth) << " " << Num(bottom + 44)
    << "\" role=\"img\" aria-label=\"pan and tilt angles\">\n";
  LegendItem(o, kPlotLeft, 16, kPanColour, "pan, measured");
  LegendItem(o, kPlotLeft + 135, 16, kTiltColour, "tilt, measured");
  double x = kPlotLeft + 270;
  const auto line_legend = [&](const char* dash, const char* text, double width) {
    o << "<line x1=\"" << Num(x) << "\" y1=\"11\" x2=\"" << Num(x + 22)
      << "\" y2=\"11\" stroke=\"#57606a\" stroke-width=\"2\" stroke-dasharray=\"" << dash
      << "\"/><text x=\"" << Num(x + 28) << "\" y=\"16\">" << text << "</text>\n";
    x += width;
  };
  if (any_command) line_legend("1.5 2.5", "commanded (dotted)", 175);
  if (any_bearing) line_legend("5 3", "bearing of the followed head (dashed)", 280);
  for (int k = 0;; ++k) {
    const double v = yt.lo + k * yt.step;
    if (v > yt.hi + 1e-9 * yt.step) break;
    o << "<line class=\"grid\" x1=\"" << Num(kPlotLeft) << "\" y1=\"" << Num(Y(v)) << "\" x2=\""
      << Num(kPlotLeft + kPlotWidth) << "\" y2=\"" << Num(Y(v)) << "\"/>\n";
    o << "<text x=\"" << Num(kPlotLeft - 8) << "\" y=\"" << Num(Y(v) + 4)
      << "\" text-anchor=\"end\">" << FormatFixed(v, yt.decimals) << "</text>\n";
  }
  o << "<text x=\"" << Num(kPlotLeft - 60) << "\" y=\"" << Num((top + bottom) / 2)
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 " << Num(kPlotLeft - 60) << " "
    << Num((top + bottom) / 2) << ")\">angle (deg)</text>\n";
  o << "<line class=\"axis\" x1=\"" << Num(kPlotLeft) << "\" y1=\"" << Num(top) << "\" x2=\""
    << Num(kPlotLeft) << "\" y2=\"" << Num(bottom) << "\"/>\n";
  DrawTimeTicks(o, axis, top, bottom);
  // One polyline per run of samples that have the angle, its points written as they come.
  auto draw = [&](const char* colour, auto get, const char* dash = nullptr) {
    bool open = false;
    auto close = [&]() {
      if (open) o << "\"/>\n";
      open = false;
    };
    s.ForEach([&](const ReportSample& r) {
      const std::optional<double> v = get(r);
      if (!v) {
        close();
        return;
      }
      if (!open) {
        o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"";
        if (dash != nullptr) {
          o << "1.5\" stroke-dasharray=\"" << dash;
        } else {
          o << "2";
        }
        o << "\" points=\"";
        open = true;
      } else {
        o << ' ';
      }
      o << Num(axis.X(r.time_s)) << "," << Num(Y(*v));
    });
    close();
  };
  draw(kPanColour, [](const ReportSample& r) { return r.pan_deg; });
  draw(kTiltColour, [](const ReportSample& r) { return r.tilt_deg; });
  draw(
      kPanColour, [](const ReportSample& r) { return r.commanded_pan_deg; }, "1.5 2.5");
  draw(
      kTiltColour, [](const ReportSample& r) { return r.commanded_tilt_deg; }, "1.5 2.5");
  draw(
      kPanColour, [](const ReportSample& r) { return r.bearing_pan_deg; }, "5 3");
  draw(
      kTiltColour, [](const ReportSample& r) { return r.bearing_tilt_deg; }, "5 3");
  o << "</svg>\n";
}

// ---- tables ----

void WriteTable(std::ostream& o, const ReportTable& t) {
  if (t.title.empty() && !t.note.empty())
    o << "<p class=\"note\">" << EscapeHtml(t.note) << "</p>\n";
  o << "<div class=\"table-wrap\"><table class=\"metrics\">\n";
  if (!t.title.empty()) {
    o << "<caption>" << EscapeHtml(t.title);
    if (!t.note.empty()) o << "<br><span class=\"note\">" << EscapeHtml(t.note) << "</span>";
    o << "</caption>\n";
  }
  o << "<thead><tr>";
  for (const std::string& h : t.header) o << "<th>" << EscapeHtml(h) << "</th>";
  o << "</tr></thead>\n<tbody>\n";
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    o << "<tr>";
    const size_t n = std::max(row.size(), t.header.size());
    for (size_t c = 0; c < n; ++c) {
      const std::string cell = c < row.size() ? row[c] : std::string();
      std::string cls = IsNumericCell(cell) ? "num" : "";
      if (r < t.cell_classes.size() && c < t.cell_classes[r].size() &&
          !t.cell_classes[r][c].empty()) {
        cls += (cls.empty() ? "" : " ") + t.cell_classes[r][c];
      }
      o << (cls.empty() ? "<td>" : "<td class=\"" + EscapeHtml(cls) + "\">");
      if (static_cast<int>(c) == t.link_column && !cell.empty()) {
        o << "<a href=\"" << EscapeHtml(cell) << "\">" << EscapeHtml(cell) << "</a></td>";
        continue;
      }
      o << EscapeHtml(cell) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody>\n</table></div>\n";
}

// The headline: figures grouped (3D head centres, interest, ... , 2D head boxes), each with a
// line on what it measures.
void WriteHeadline(std::ostream& o, const std::vector<HeadlineFigure>& figures) {
  if (figures.empty()) return;
  o << "<section id=\"headline\">\n<h2>Headline</h2>\n<div class=\"headline\">\n";
  std::string group;
  for (const HeadlineFigure& f : figures) {
    if (f.group != group) {
      if (!group.empty()) o << "</div>\n";
      group = f.group;
      o << "<div class=\"figure-group\"><h3>" << EscapeHtml(group) << "</h3>\n";
    }
    // "0.93 (0.90 to 0.95, 5 of 5 seeds)": the value large, its spread small.
    const std::size_t paren = f.value.find(" (");
    o << "<div class=\"figure\"><span class=\"figure-value\">"
      << EscapeHtml(f.value.substr(0, paren)) << "</span> <span class=\"figure-label\">"
      << EscapeHtml(f.label) << "</span>";
    if (paren != std::string::npos) {
      o << "<div class=\"figure-spread\">" << EscapeHtml(f.value.substr(paren + 1)) << "</div>";
    }
    o << "<div class=\"figure-meaning\">" << EscapeHtml(f.meaning) << "</div></div>\n";
  }
  if (!group.empty()) o << "</div>\n";
  o << "</div>\n</section>\n";
}

std::string RowClass(const Expectation& e) {
  if (e.report_only) return "report";
  if (!e.known_failure.empty()) return "known";
  return e.pass ? "pass" : "fail";
}

void WriteRunPlots(std::ostream& o, const std::vector<ReportPerson>& persons,
                   const std::vector<ReportRunPlot>& run_plots, const std::string& title,
                   const std::string& note);

// The timeline and pan/tilt plot of this run, then of each other run (run_plots).
void WritePlots(std::ostream& o, const ReportInput& in) {
  const Series series = SeriesOf(in);
  if (!series.empty() || in.run_plots.empty()) {
    o << "<section id=\"timeline\">\n<h2>Intent and attention</h2>\n";
    if (series.empty()) {
      o << "<p class=\"empty\">No time series was recorded.</p>\n";
    } else {
      TimelineSvg(o, in.persons, series);
    }
    o << "</section>\n";
    o << "<section id=\"pan-tilt\">\n<h2>Pan and tilt</h2>\n";
    bool any_angle = false;
    series.ForEach([&](const ReportSample& s) {
      any_angle = any_angle || s.pan_deg.has_value() || s.tilt_deg.has_value();
    });
    if (!any_angle) {
      o << "<p class=\"empty\">No pan/tilt angles were recorded.</p>\n";
    } else {
      PanTiltSvg(o, series);
    }
    o << "</section>\n";
  }
  WriteRunPlots(o, in.persons, in.run_plots, "Intent and attention, pan and tilt, per run", "");
}

void WriteHead(std::ostream& o, const std::string& title) {
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
    << EscapeHtml(title) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n<main>\n";
}

void WriteSummaryList(std::ostream& o,
                      const std::vector<std::pair<std::string, std::string>>& summary) {
  if (summary.empty()) return;
  o << "<dl class=\"summary\">\n";
  for (const auto& [k, v] : summary) {
    o << "<dt>" << EscapeHtml(k) << "</dt><dd>" << EscapeHtml(v) << "</dd>\n";
  }
  o << "</dl>\n";
}

void WriteFile(const std::string& html, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << html;
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void WriteRunPlots(std::ostream& o, const std::vector<ReportPerson>& persons,
                   const std::vector<ReportRunPlot>& run_plots, const std::string& title,
                   const std::string& note) {
  if (run_plots.empty()) return;
  o << "<section id=\"runs\">\n<h2>" << EscapeHtml(title) << "</h2>\n";
  if (!note.empty()) o << "<p class=\"note\">" << EscapeHtml(note) << "</p>\n";
  for (const ReportRunPlot& r : run_plots) {
    const Series one = SeriesOf(r);
    o << "<h3>" << EscapeHtml(r.title);
    if (!r.href.empty()) {
      o << " <a href=\"" << EscapeHtml(r.href) << "\">(its report)</a>";
    }
    o << "</h3>\n";
    if (one.empty()) {
      o << "<p class=\"empty\">No time series was recorded.</p>\n";
      continue;
    }
    o << "<div class=\"run-plots\">";
    TimelineSvg(o, persons, one);
    PanTiltSvg(o, one);
    o << "</div>\n";
  }
  o << "</section>\n";
}

void WriteExpectations(std::ostream& o, const std::vector<Expectation>& ex) {
  if (ex.empty()) {
    o << "<p class=\"empty\">No expectations were given.</p>\n";
    return;
  }
  o << "<div class=\"table-wrap\"><table class=\"expectations\">\n<thead><tr><th>Result</th>"
       "<th>Where</th><th>Metric</th><th>Scope</th><th>Value</th><th>Required</th><th>Note</th>"
       "</tr></thead>\n<tbody>\n";
  for (const Expectation& e : ex) {
    std::string note;
    if (!e.known_failure.empty()) note = "known failure: " + e.known_failure;
    if (e.Outcome() == "FIXED?") note += " (it holds now: remove known_failure?)";
    if (e.report_only) note = "measured and shown, never failing";
    if (e.runs > 0) {
      note += std::string(note.empty() ? "" : "; ") + "median of " + std::to_string(e.present) +
              " of " + std::to_string(e.runs) + " seeds" +
              (e.present < e.runs ? " (the others did not produce it)" : "");
    }
    if (!e.value) note += std::string(note.empty() ? "" : "; ") + "not measured";
    o << "<tr class=\"" << RowClass(e) << "\"><td class=\"result\">" << EscapeHtml(e.Outcome())
      << "</td><td>" << EscapeHtml(e.name) << "</td><td><code>" << EscapeHtml(e.metric)
      << "</code></td><td>" << EscapeHtml(e.scope.empty() ? "run" : e.scope)
      << "</td><td class=\"num\">" << Opt(e.value, 3) << "</td><td>"
      << (e.comparison.empty() ? std::string("-")
                               : EscapeHtml(e.comparison) + " " + FormatFixed(e.threshold, 3))
      << "</td><td>" << EscapeHtml(note) << "</td></tr>\n";
  }
  o << "</tbody>\n</table></div>\n";
}

}  // namespace

std::string Base64Encode(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    const std::uint32_t v = (bytes[i] << 16) | (rest == 2 ? bytes[i + 1] << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string FormatFixed(double value, int decimals) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  std::array<char, 512> buf;
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value,
                                       std::chars_format::fixed, std::max(0, decimals));
  if (ec != std::errc()) return std::to_string(value);
  std::string s(buf.data(), ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

Expectation MakeExpectation(std::string name, std::string metric, std::string comparison,
                            double threshold, std::optional<double> value) {
  Expectation e;
  e.name = std::move(name);
  e.metric = std::move(metric);
  e.comparison = std::move(comparison);
  e.threshold = threshold;
  e.value = value;
  const std::string& c = e.comparison;
  if (c != ">=" && c != ">" && c != "<=" && c != "<" && c != "==") {
    throw std::invalid_argument("expectation '" + e.name + "': comparison '" + c +
                                "' is not one of >=, >, <=, <, ==");
  }
  if (value.has_value()) {
    const double v = *value;
    e.pass = c == ">="   ? v >= threshold
             : c == ">"  ? v > threshold
             : c == "<=" ? v <= threshold
             : c == "<"  ? v < threshold
                         : v == threshold;
  }
  return e;
}

std::string Expectation::Outcome() const {
  if (report_only) return "REPORT";
  if (!known_failure.empty()) return pass ? "FIXED?" : "KNOWN FAILURE";
  return pass ? "PASS" : "FAIL";
}

Verdict VerdictOf(const std::vector<Expectation>& expectations) {
  Verdict v;
  for (const Expectation& e : expectations) {
    const std::string outcome = e.Outcome();
    if (outcome == "REPORT") ++v.report_only;
    if (outcome == "PASS") ++v.passed;
    if (outcome == "FAIL") ++v.failed;
    if (outcome == "KNOWN FAILURE") ++v.known_failures;
    if (outcome == "FIXED?") ++v.fixed;
  }
  const int checked = v.passed + v.failed + v.known_failures + v.fixed;
  const auto plural = [](int n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  std::ostringstream t;
  if (checked == 0) {
    v.css = "none";
    t << "no expectations checked";
  } else if (v.failed > 0) {
    v.css = "fail";
    t << "FAIL: " << plural(v.failed, "expectation") << " of " << checked << " failed";
  } else if (v.known_failures + v.fixed > 0) {
    v.css = "known";
    t << "PASS with " << plural(v.known_failures, "known failure") << ": " << v.passed + v.fixed
      << " of " << checked << " expectations met; the known failures do not fail the run";
    if (v.fixed > 0) t << " (" << v.fixed << " now holds)";
  } else {
    v.css = "pass";
    t << "PASS: " << v.passed << " of " << checked << " expectations met";
  }
  if (v.report_only > 0) t << "; " << plural(v.report_only, "report-only check") << " shown";
  v.text = t.str();
  return v;
}

// The page of BuildHtmlReport, written to `o` as it is composed (a long run's report is never
// held whole in memory); the input validated.
void WriteHtmlReportTo(std::ostream& o, const ReportInput& in) {
  WriteHead(o, in.title);

  // Header: title, verdict, summary.
  o << "<header>\n<h1>" << EscapeHtml(in.title) << "</h1>\n";
  const Verdict verdict = VerdictOf(in.expectations);
  o << "<p class=\"verdict " << verdict.css << "\">" << EscapeHtml(verdict.text) << "</p>\n";
  if (verdict.css != "none") {
    o << "<p class=\"verdict-why\">The badge is the expectations' verdict (below), on the "
         "metrics they name; the other figures are shown, not checked.</p>\n";
  }
  WriteSummaryList(o, in.summary);
  o << "</header>\n";
  WriteHeadline(o, in.headline);

  o << "<section id=\"expectations\">\n<h2>Expectations</h2>\n";
  WriteExpectations(o, in.expectations);
  o << "</section>\n";

  WritePlots(o, in);
  o << "<section id=\"metrics\">\n<h2>Metrics</h2>\n";
  if (in.tables.empty()) o << "<p class=\"empty\">No metrics were given.</p>\n";
  o << "<div class=\"metrics-grid\">\n";
  for (const ReportTable& t : in.tables) WriteTable(o, t);
  o << "</div>\n</section>\n";

  if (!in.plan_view_png.empty()) {
    o << "<section id=\"plan-view\">\n<h2>Plan view</h2>\n<figure><img src=\"data:image/png;"
         "base64,"
      << Base64Encode(in.plan_view_png) << "\" width=\"" << BigEndian32(in.plan_view_png, 16)
      << "\" height=\"" << BigEndian32(in.plan_view_png, 20)
      << "\" alt=\"the scenario seen from above\"><figcaption>The scenario seen from above "
         "(heed check draws it): the room, props, the rig's field of view at the start angles, "
         "each person's path with times (thick while intending), the intent intervals."
         "</figcaption></figure>\n</section>\n";
  }
  // A report over several runs links each run's own report, which has its key frames.
  if (in.key_frames.empty() && !in.run_plots.empty()) {
    o << "</main>\n</body>\n</html>\n";
    return;
  }
  o << "<section id=\"key-frames\">\n<h2>Key frames</h2>\n";
  if (in.key_frames.empty()) o << "<p class=\"empty\">No key frames were given.</p>\n";
  o << "<div class=\"key-frame-grid\">\n";
  for (const KeyFrame& k : in.key_frames) {
    const std::string caption =
        k.time_s.has_value() ? FormatFixed(*k.time_s, 2) + " s, " + k.caption : k.caption;
    o << "<figure><img src=\"data:image/png;base64," << Base64Encode(k.png) << "\" width=\""
      << BigEndian32(k.png, 16) << "\" height=\"" << BigEndian32(k.png, 20) << "\" alt=\""
      << EscapeHtml(caption) << "\"><figcaption>" << EscapeHtml(caption)
      << "</figcaption></figure>\n";
  }
  o << "</div>\n</section>\n</main>\n</body>\n</html>\n";
}

std::string BuildHtmlReport(const ReportInput& in) {
  ValidateInput(in);
  std::ostringstream o;
  WriteHtmlReportTo(o, in);
  return o.str();
}

void WriteHtmlReport(const ReportInput& input, const std::filesystem::path& path) {
  ValidateInput(input);  // before the file is opened: a bad input leaves no page behind
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  WriteHtmlReportTo(out, input);
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

std::string BuildSummaryPage(const SummaryPageInput& in) {
  for (const ReportRunPlot& r : in.run_plots) ValidateSeries(SeriesOf(r));
  std::ostringstream o;
  WriteHead(o, in.title);
  o << "<header>\n<h1>" << EscapeHtml(in.title) << "</h1>\n";
  o << "<p class=\"verdict " << EscapeHtml(in.verdict_css) << "\">" << EscapeHtml(in.verdict_text)
    << "</p>\n";
  WriteSummaryList(o, in.summary);
  o << "</header>\n";
  for (std::size_t k = 0; k < in.tables.size(); ++k) {
    o << "<section id=\"table-" << k + 1 << "\">\n<h2>" << EscapeHtml(in.tables[k].title)
      << "</h2>\n";
    ReportTable t = in.tables[k];
    t.title.clear();
    WriteTable(o, t);
    o << "</section>\n";
  }
  WriteRunPlots(o, in.persons, in.run_plots, in.plots_title, in.plots_note);
  o << "</main>\n</body>\n</html>\n";
  return o.str();
}

void WriteSummaryPage(const SummaryPageInput& input, const std::filesystem::path& path) {
  WriteFile(BuildSummaryPage(input), path);
}

// ---- tables of results ----

ReportTable TrackingSummaryTable(const std::string& title, const TrackingMetrics& m) {
  const ClearResult& c = m.clear;
  const IdentityResult& i = m.identity;
  const HotaResult& h = m.hota;
  ReportTable t{title, {"metric", "value"}, {}};
  auto add = [&](const std::string& k, const std::string& v) { t.rows.push_back({k, v}); };
  add("HOTA", FormatFixed(h.hota_mean, 3));
  add("DetA", FormatFixed(h.det_a_mean, 3));
  add("AssA", FormatFixed(h.ass_a_mean, 3));
  add("LocA", FormatFixed(h.loc_a_mean, 3));
  add("MOTA", FormatFixed(c.mota, 3));
  add("MOTP", FormatFixed(c.motp, 3));
  add("IDF1", FormatFixed(i.idf1, 3));
  add("IDP", FormatFixed(i.idp, 3));
  add("IDR", FormatFixed(i.idr, 3));
  add("TP", std::to_string(c.tp));
  add("FN", std::to_string(c.fn));
  add("FP", std::to_string(c.fp));
  add("IDSW", std::to_string(c.idsw));
  add("Frag", std::to_string(c.frag));
  add("MT / PT / ML",
      std::to_string(c.mt) + " / " + std::to_string(c.pt) + " / " + std::to_string(c.ml));
  return t;
}

ReportTable TrackingPerPersonTable(const std::string& title, const TrackingMetrics& m) {
  ReportTable t{
      title,
      {"person", "frames", "matched", "ratio", "status", "IDSW", "Frag", "ID track", "IDTP"},
      {}};
  for (const ClearPerGt& p : m.clear.per_gt) {
    std::string track = "n/a";
    std::string idtp = "0";
    for (const IdentityPerGt& q : m.identity.per_gt) {
      if (q.gt_id != p.gt_id) continue;
      track = OptInt(q.tracker_id);
      idtp = std::to_string(q.idtp);
    }
    t.rows.push_back({std::to_string(p.gt_id), std::to_string(p.frames), std::to_string(p.matched),
                      FormatFixed(p.tracked_ratio, 3), ToString(p.status), std::to_string(p.idsw),
                      std::to_string(p.frag), track, idtp});
  }
  return t;
}

ReportTable InterestSummaryTable(const std::string& title, const InterestMetrics& m) {
  ReportTable t{title, {"metric", "value"}, {}};
  auto add = [&](const std::string& k, const std::string& v) { t.rows.push_back({k, v}); };
  add("precision", FormatFixed(m.precision, 3));
  add("recall", FormatFixed(m.recall, 3));
  add("F1", FormatFixed(m.f1, 3));
  add("TP / FP / FN / TN frames", std::to_string(m.tp) + " / " + std::to_string(m.fp) + " / " +
                                      std::to_string(m.fn) + " / " + std::to_string(m.tn));
  add("intent intervals", std::to_string(m.intervals.size()));
  add("never attended", std::to_string(m.intervals_never_attended));
  add("mean onset latency (s)", Opt(m.mean_latency_s, 2));
  add("median onset latency (s)", Opt(m.median_latency_s, 2));
  add("max onset latency (s)", Opt(m.max_latency_s, 2));
  add("attention without intent (s)", FormatFixed(m.attention_without_intent_s, 2));
  add("attention on no person (s)", FormatFixed(m.attention_unmatched_s, 2));
  add("attention switches", std::to_string(m.attention_switches));
  return t;
}

ReportTable InterestPerPersonTable(const std::string& title, const InterestMetrics& m) {
  ReportTable t{
      title,
      {"person", "intent (s)", "attended (s)", "attended with intent (frames)",
       "attended without intent (s)", "intervals", "attended intervals", "mean latency (s)"},
      {}};
  for (const InterestPerPerson& p : m.per_person) {
    t.rows.push_back({std::to_string(p.gt_id), FormatFixed(p.intent_s, 2),
                      FormatFixed(p.attended_s, 2), std::to_string(p.attended_with_intent_frames),
                      FormatFixed(p.attended_without_intent_s, 2), std::to_string(p.intervals),
                      std::to_string(p.intervals_attended), Opt(p.mean_latency_s, 2)});
  }
  return t;
}

ReportTable IntentIntervalTable(const std::string& title, const InterestMetrics& m) {
  ReportTable t{title, {"person", "start (s)", "end (s)", "latency (s)"}, {}};
  for (const IntentInterval& iv : m.intervals) {
    t.rows.push_back({std::to_string(iv.gt_id), FormatFixed(iv.start_s, 2),
                      FormatFixed(iv.end_s, 2),
                      iv.latency_s ? FormatFixed(*iv.latency_s, 2) : "never attended"});
  }
  return t;
}

ReportTable CentringSummaryTable(const std::string& title, const CentringMetrics& m) {
  ReportTable t{title, {"metric", "value"}, {}};
  auto add = [&](const std::string& k, const std::string& v) { t.rows.push_back({k, v}); };
  add("centred fraction", FormatFixed(m.centred_fraction, 3));
  add("centred / attended frames",
      std::to_string(m.centred_frames) + " / " + std::to_string(m.attended_frames));
  add("attended frames without face", std::to_string(m.no_face_frames));
  add("mean |u - cx| / W", FormatFixed(m.mean_abs_du_fraction, 3));
  add("mean |v - cy| / H", FormatFixed(m.mean_abs_dv_fraction, 3));
  add("first intent (s)", Opt(m.first_intent_s, 2));
  add("time to acquire (s)", Opt(m.time_to_acquire_s, 2));
  add("acquired person", OptInt(m.acquired_gt_id));
  for (const CentringPerPerson& p : m.per_person) {
    add("person " + std::to_string(p.gt_id) + " centred",
        FormatFixed(p.centred_fraction, 3) + " (" + std::to_string(p.centred_frames) + " / " +
            std::to_string(p.attended_frames) + ")");
  }
  return t;
}

}  // namespace heed::scoring
