// scoring/ may include only Eigen, nlohmann-json, the C++ standard library, its own headers and
// the project's header-only common/ (which includes only standard headers: tracker/'s boundary test
// checks that): it reads ground truth and tracker outputs as plain data and knows neither the
// simulator, the tracker, the scenario files nor OpenCV. Scans every scoring source file and its
// link line.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "source_tree.h"

namespace boundary_test {

namespace fs = std::filesystem;

std::vector<fs::path> ScoringSources() {
  std::vector<fs::path> files;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(heed::test::SourceDir()) / "scoring")) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cc")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// An include is allowed when it is Eigen, nlohmann, scoring's own, common/'s, or a standard header.
bool Allowed(const std::string& target, bool angle) {
  if (!angle)
    return target.rfind("heed/scoring/", 0) == 0 || target.rfind("heed/common/", 0) == 0 ||
           target.find('/') == std::string::npos;
  if (target.rfind("Eigen/", 0) == 0 || target.rfind("nlohmann/", 0) == 0) return true;
  return !target.empty() && std::all_of(target.begin(), target.end(),
                                        [](char c) { return c == '_' || std::islower(c); });
}

TEST(ScoringBoundary, FindsTheScoringSources) { EXPECT_GE(ScoringSources().size(), 20u); }

TEST(ScoringBoundary, ScoringIncludesOnlyEigenJsonAndStd) {
  int includes = 0;
  for (const fs::path& file : ScoringSources()) {
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const std::size_t hash = line.find_first_not_of(" \t");
      if (hash == std::string::npos || line[hash] != '#') continue;
      const std::size_t kw = line.find_first_not_of(" \t", hash + 1);
      if (kw == std::string::npos || line.compare(kw, 7, "include") != 0) continue;
      const std::size_t open = line.find_first_of("<\"", kw + 7);
      if (open == std::string::npos) continue;
      const std::size_t close = line.find(line[open] == '<' ? '>' : '"', open + 1);
      if (close == std::string::npos) continue;
      ++includes;
      const std::string target = line.substr(open + 1, close - open - 1);
      EXPECT_TRUE(Allowed(target, line[open] == '<'))
          << "include outside Eigen/nlohmann/std/scoring/common: " << file.string() << ":" << n
          << ": " << target;
    }
  }
  EXPECT_GT(includes, 30);
}

TEST(ScoringBoundary, ScoringLinksOnlyEigenAndJson) {
  std::ifstream in(fs::path(heed::test::SourceDir()) / "scoring" / "CMakeLists.txt");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("target_link_libraries") != std::string::npos) text += line + "\n";
  }
  EXPECT_THAT(text, ::testing::HasSubstr("Eigen3::Eigen"));
  for (const char* f : {"heed_tracker", "heed_sim", "heed_scenes", "heed_io", "opencv"}) {
    EXPECT_EQ(text.find(f), std::string::npos) << f;
  }
}

}  // namespace boundary_test
