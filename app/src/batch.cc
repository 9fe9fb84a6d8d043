#include "heed/app/batch.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "heed/app/progress.h"
#include "heed/app/run.h"
#include "heed/io/json.h"
#include "heed/loop/scorer.h"
#include "heed/scoring/policy.h"

extern char** environ;

namespace heed::app {

namespace fs = std::filesystem;

void ParseShard(const std::string& text, int* index, int* count) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t used_k = 0, used_n = 0;
    const int k = std::stoi(text.substr(0, slash), &used_k);
    const int n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1 || n < 1 || k < 0 || k >= n) {
      throw std::invalid_argument("");
    }
    *index = k;
    *count = n;
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/N with 0 <= K < N, e.g. 0/4");
  }
}

std::vector<std::string> ListScenarios(const BatchOptions& o) {
  std::vector<std::string> all;
  for (const std::string& p : o.paths) {
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.path().extension() == ".yaml") all.push_back(e.path().string());
      }
    } else if (fs::is_regular_file(p) && fs::path(p).extension() == ".yaml") {
      all.push_back(p);
    } else {
      throw std::invalid_argument(p + ": not a scenario file (.yaml) or a folder of them");
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<std::string> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % o.shard_count) == o.shard_index) mine.push_back(all[i]);
  }
  return mine;
}

namespace {

struct Job {
  std::string scenario, seed, profile, out_dir;
};

pid_t Spawn(const std::string& binary, const Job& job, const std::string& mode, int jobs) {
  std::vector<std::string> args = {binary, "run", job.scenario, "--out", job.out_dir, "--quiet"};
  if (!job.seed.empty()) args.insert(args.end(), {"--seed", job.seed});
  if (!job.profile.empty()) args.insert(args.end(), {"--tracker", job.profile});
  if (!mode.empty()) args.insert(args.end(), {"--mode", mode});
  if (jobs > 1) args.insert(args.end(), {"--threads", "1"});  // the jobs fill the cores
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  fs::create_directories(job.out_dir);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = job.out_dir + "/run.log";
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(binary + ": cannot start: " + std::strerror(rc));
  return pid;
}

std::string Verdict(int code) {
  return code == 0 ? "pass" : code == 1 ? "FAIL" : code == 2 ? "bad input" : "error";
}

}  // namespace

std::string SummaryMarkdown(const std::vector<BatchRow>& rows) {
  std::ostringstream md;
  // Boxes (2D, IoU 0.5) and head centres (3D, 300 mm); tracker/README.md says why they differ.
  md << "| scenario | seed | result | MOTA | IDF1 | HOTA | 3D MOTA | 3D IDF1 | interest F1 | "
        "latency s | centred | x realtime |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BatchRow& r : rows) {
    md << "| " << fs::path(r.scenario).stem().string() << " | " << (r.seed.empty() ? "-" : r.seed)
       << " | " << Verdict(r.exit_code) << " | "
       << scoring::MetricCell(r.metrics, "tracking.clear.mota", 3) << " | "
       << scoring::MetricCell(r.metrics, "tracking.identity.idf1", 3) << " | "
       << scoring::MetricCell(r.metrics, "tracking.hota.hota", 3) << " | "
       << scoring::MetricCell(r.metrics, "tracking_3d.clear.mota", 3) << " | "
       << scoring::MetricCell(r.metrics, "tracking_3d.identity.idf1", 3) << " | "
       << scoring::MetricCell(r.metrics, "interest.f1", 3) << " | "
       << scoring::MetricCell(r.metrics, "interest.mean_latency_s", 2) << " | "
       << scoring::MetricCell(r.metrics, "centring.centred_fraction", 2) << " | "
       << scoring::MetricCell(r.metrics, "timing.realtime_factor", 1) << " |\n";
  }
  return md.str();
}

std::string CompareMarkdown(const std::vector<BatchRow>& rows) {
  static const struct {
    const char* label;
    const char* path;
    int decimals;
  } kMetrics[] = {
      {"MOTA", "tracking.clear.mota", 3},          {"IDF1", "tracking.identity.idf1", 3},
      {"HOTA", "tracking.hota.hota", 3},           {"3D MOTA", "tracking_3d.clear.mota", 3},
      {"3D IDF1", "tracking_3d.identity.idf1", 3}, {"interest F1", "interest.f1", 3},
      {"latency s", "interest.mean_latency_s", 2}, {"centred", "centring.centred_fraction", 2}};
  // (scenario, seed) in first-seen order, each with its seed and heed row.
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::map<std::string, const BatchRow*>> by_key;
  for (const BatchRow& r : rows) {
    const auto key = std::make_pair(r.scenario, r.seed);
    if (!by_key.count(key)) keys.push_back(key);
    by_key[key][r.profile] = &r;
  }
  std::ostringstream md;
  for (const auto& key : keys) {
    const auto& p = by_key[key];
    const BatchRow* seed = p.count("seed") ? p.at("seed") : nullptr;
    const BatchRow* heed = p.count("heed") ? p.at("heed") : nullptr;
    md << "### " << fs::path(key.first).stem().string()
       << (key.second.empty() ? "" : " seed " + key.second) << "\n\n"
       << "| metric | seed | heed |\n|---|---|---|\n";
    md << "| result | " << (seed ? Verdict(seed->exit_code) : "-") << " | "
       << (heed ? Verdict(heed->exit_code) : "-") << " |\n";
    for (const auto& m : kMetrics) {
      md << "| " << m.label << " | "
         << (seed ? scoring::MetricCell(seed->metrics, m.path, m.decimals) : "-") << " | "
         << (heed ? scoring::MetricCell(heed->metrics, m.path, m.decimals) : "-") << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

std::vector<BatchRow> RunBatch(const BatchOptions& o) {
  if (o.jobs < 1)
    throw std::invalid_argument("--jobs " + std::to_string(o.jobs) + ": expected >= 1");
  const std::vector<std::string> scenarios = ListScenarios(o);
  std::vector<Job> jobs;
  const std::vector<std::string> profiles = o.compare_profiles
                                                ? std::vector<std::string>{"seed", "heed"}
                                                : std::vector<std::string>{o.tracker_profile};
  for (const std::string& profile : profiles) {
    const std::string dir = o.compare_profiles ? o.out_dir + "/" + profile : o.out_dir;
    for (const std::string& s : scenarios) {
      const std::string stem = fs::path(s).stem().string();
      if (o.seeds.empty()) {
        jobs.push_back({s, "", profile, dir + "/" + stem});
      } else {
        for (unsigned long long seed : o.seeds) {
          jobs.push_back({s, std::to_string(seed), profile,
                          dir + "/" + stem + "_seed" + std::to_string(seed)});
        }
      }
    }
  }
  std::vector<BatchRow> rows(jobs.size());
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::size_t next = 0, done = 0;
  const auto batch_start = std::chrono::steady_clock::now();
  while (done < jobs.size()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < o.jobs) {
      running[Spawn(o.heed_binary, jobs[next], o.mode, o.jobs)] = {
          next, std::chrono::steady_clock::now()};
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const auto [index, start] = it->second;
    running.erase(it);
    BatchRow& row = rows[index];
    row.scenario = jobs[index].scenario;
    row.seed = jobs[index].seed;
    row.profile = jobs[index].profile;
    row.out_dir = jobs[index].out_dir;
    row.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ifstream metrics(row.out_dir + "/metrics.json");
    if (metrics) {
      try {
        row.metrics = nlohmann::json::parse(metrics);
      } catch (const nlohmann::json::parse_error&) {
      }
    }
    ++done;
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count();
    const std::string eta =
        EtaText(elapsed_s, static_cast<std::int64_t>(done), static_cast<std::int64_t>(jobs.size()));
    std::fprintf(stderr, "[%zu/%zu] %-9s %s (%.1f s)%s%s\n", done, jobs.size(),
                 Verdict(row.exit_code).c_str(), row.scenario.c_str(), row.wall_s,
                 eta.empty() ? "" : ", ", eta.c_str());
  }
  WriteBatchSummaries(rows, o.out_dir);
  std::printf("%s", SummaryMarkdown(rows).c_str());
  if (o.compare_profiles) std::printf("\n%s", CompareMarkdown(rows).c_str());
  return rows;
}

namespace {

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

bool HasBothProfiles(const std::vector<BatchRow>& rows) {
  bool seed = false, heed = false;
  for (const BatchRow& r : rows) {
    seed = seed || r.profile == "seed";
    heed = heed || r.profile == "heed";
  }
  return seed && heed;
}

}  // namespace

void WriteBatchSummaries(const std::vector<BatchRow>& rows, const std::string& out_dir) {
  fs::create_directories(out_dir);
  nlohmann::json summary = nlohmann::json::array();
  for (const BatchRow& r : rows) {
    summary.push_back({{"scenario", r.scenario},
                       {"seed", r.seed},
                       {"profile", r.profile},
                       {"exit_code", r.exit_code},
                       {"result", Verdict(r.exit_code)},
                       {"wall_s", r.wall_s},
                       {"out_dir", r.out_dir},
                       {"metrics", r.metrics}});
  }
  loop::WriteJsonFile(out_dir + "/summary.json", summary);
  WriteText(fs::path(out_dir) / "summary.md", SummaryMarkdown(rows));
  WriteSummaryHtml(rows, out_dir);
  if (HasBothProfiles(rows)) WriteText(fs::path(out_dir) / "compare.md", CompareMarkdown(rows));
}

std::vector<BatchRow> ReadSummaryJson(const std::string& path) {
  if (!fs::is_regular_file(path)) {
    throw std::invalid_argument(path + ": cannot read (not a heed batch output folder?)");
  }
  const nlohmann::json j = io::ReadJsonFile(path);
  if (!j.is_array()) throw std::invalid_argument(path + ": expected a list of runs");
  std::vector<BatchRow> rows;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& e = j[i];
    const std::string where = path + ": run " + std::to_string(i + 1);
    const auto text = [&](const char* key) {
      if (!e.is_object() || !e.contains(key) || !e[key].is_string()) {
        throw std::invalid_argument(where + ": '" + key + "' missing or not text");
      }
      return e[key].get<std::string>();
    };
    BatchRow r;
    r.scenario = text("scenario");
    r.seed = text("seed");
    r.profile = text("profile");
    r.out_dir = text("out_dir");
    if (!e.contains("exit_code") || !e["exit_code"].is_number_integer()) {
      throw std::invalid_argument(where + ": 'exit_code' missing or not an integer");
    }
    r.exit_code = e["exit_code"].get<int>();
    r.wall_s = e.value("wall_s", 0.0);
    r.metrics = e.value("metrics", nlohmann::json());
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<BatchRow> MergeBatches(const std::vector<std::string>& dirs,
                                   const std::string& out_dir) {
  std::vector<BatchRow> rows;
  std::map<std::string, std::size_t> profile_rank, seed_rank;
  std::map<std::tuple<std::string, std::string, std::string>, std::string> seen;
  for (const std::string& dir : dirs) {
    const std::string path = (fs::path(dir) / "summary.json").string();
    for (BatchRow& r : ReadSummaryJson(path)) {
      const auto key = std::make_tuple(r.profile, r.scenario, r.seed);
      if (seen.count(key)) {
        throw std::invalid_argument(path + ": " + r.scenario +
                                    (r.seed.empty() ? "" : " seed " + r.seed) + " is also in " +
                                    seen[key] + ": not shards of one sweep");
      }
      seen[key] = path;
      profile_rank.emplace(r.profile, profile_rank.size());
      seed_rank.emplace(r.seed, seed_rank.size());
      rows.push_back(std::move(r));
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [&](const BatchRow& a, const BatchRow& b) {
    return std::make_tuple(profile_rank[a.profile], a.scenario, seed_rank[a.seed]) <
           std::make_tuple(profile_rank[b.profile], b.scenario, seed_rank[b.seed]);
  });
  WriteBatchSummaries(rows, out_dir);
  return rows;
}

}  // namespace heed::app
