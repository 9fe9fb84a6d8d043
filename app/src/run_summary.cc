#include "heed/app/run_summary.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "heed/scoring/policy.h"

namespace heed::app {

namespace {

// printf into a std::string.
[[gnu::format(printf, 2, 3)]] void Append(std::string* out, const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    std::string buf(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(buf.data(), buf.size(), format, again);
    buf.resize(static_cast<std::size_t>(n));
    *out += buf;
  }
  va_end(again);
}

}  // namespace

std::string RunSummaryText(const loop::RunResult& r, const std::string& out_dir) {
  const auto& m = r.metrics;
  auto num = [&](const char* path) {
    const auto v = scoring::MetricAt(m, path);
    return v ? *v : std::nan("");
  };
  std::string text;
  Append(&text,
         "%s: %lld frames, MOTA %.3f, IDF1 %.3f, HOTA %.3f, interest F1 %.3f, %.1fx realtime\n",
         m.value("scenario", "").c_str(), static_cast<long long>(r.frames),
         num("tracking.clear.mota"), num("tracking.identity.idf1"), num("tracking.hota.hota"),
         num("interest.f1"), num("timing.realtime_factor"));
  if (m.contains("seeds")) {
    Append(&text, "  (medians over seeds %s; each seed's outputs in %s/seed_N/)\n",
           m["seeds"].dump().c_str(), out_dir.c_str());
  }
  for (const auto& e : m["expectations"]) {
    // outcome: PASS, FAIL, KNOWN FAILURE, FIXED? or REPORT (scoring::Expectation::Outcome).
    const std::string scope = e.value("scope", "");
    const std::string scope_text = scope.empty() ? "" : " [" + scope + "]";
    Append(&text, "  %s  %s%s %s %g (measured %s)\n", e.value("outcome", "?").c_str(),
           e.value("metric", "").c_str(), scope_text.c_str(), e.value("comparison", "").c_str(),
           e.value("threshold", 0.0),
           e["value"].is_number() ? std::to_string(e["value"].get<double>()).c_str() : "none");
  }
  Append(&text, "report: %s/report.html\n", out_dir.c_str());
  if (r.stopped) {
    Append(&text, "stopped after %lld frames: the metrics cover those frames only\n",
           static_cast<long long>(r.frames));
  }
  return text;
}

std::string TrackSummaryText(const TrackResult& track, const std::string& out_dir) {
  const loop::TrackSummary& s = track.summary;
  std::string text;
  Append(&text, "%lld frames: heads seen in %lld, someone interested in %lld, %d head ids\n",
         static_cast<long long>(s.frames), static_cast<long long>(s.frames_with_heads),
         static_cast<long long>(s.frames_interested), s.distinct_ids);
  Append(&text, "tracker step: %.2f ms median\n", track.median_step_ms);
  Append(&text,
         "no ground truth in the session (not recorded by heed run): wrote %s/outputs.jsonl "
         "and %s/tracks.txt\n",
         out_dir.c_str(), out_dir.c_str());
  return text;
}

std::string LiveSummaryText(const LiveSummary& summary, const LiveOptions& options) {
  std::string text;
  Append(&text, "%lld frames (%s); outputs in %s/outputs.jsonl",
         static_cast<long long>(summary.frames), summary.message.c_str(), options.out_dir.c_str());
  if (!options.record_dir.empty()) {
    Append(&text, "; %lld frames recorded in %s", static_cast<long long>(summary.frames_recorded),
           options.record_dir.c_str());
  }
  text += "\n";
  return text;
}

BatchCounts CountBatch(const std::vector<BatchRow>& rows) {
  BatchCounts c;
  for (const BatchRow& r : rows) {
    if (r.exit_code == 0) {
      ++c.passed;
    } else if (r.exit_code == 1) {
      ++c.failed;
    } else {
      ++c.errors;
    }
  }
  return c;
}

}  // namespace heed::app
