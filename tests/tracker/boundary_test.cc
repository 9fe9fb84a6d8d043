// tracker/ may include only OpenCV, Eigen, the C++ standard library, its own headers and the
// project's header-only common/ (the checked numeric conversion), which itself includes only the
// standard library and links nothing (no simulator, hardware, GL, assimp, libusb, dc1394): scans
// every tracker and common source file.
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

std::vector<fs::path> SourcesOf(const std::string& module) {
  std::vector<fs::path> files;
  const fs::path root = fs::path(heed::test::SourceDir()) / module;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cc" || ext == ".hpp" || ext == ".cpp"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}
std::vector<fs::path> TrackerSources() { return SourcesOf("tracker"); }

bool IsStandardHeader(const std::string& target) {
  // Standard library headers have no extension and no directory.
  return !target.empty() && std::all_of(target.begin(), target.end(),
                                        [](char c) { return c == '_' || std::islower(c); });
}

// Every #include of `file`: (target, angle brackets?, line number).
struct Include {
  std::string target;
  bool angle;
  int line;
};
std::vector<Include> IncludesOf(const fs::path& file) {
  std::vector<Include> out;
  std::ifstream in(file);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    // #include <target> or "target"
    const std::size_t hash = line.find_first_not_of(" \t");
    if (hash == std::string::npos || line[hash] != '#') continue;
    const std::size_t kw = line.find_first_not_of(" \t", hash + 1);
    if (kw == std::string::npos || line.compare(kw, 7, "include") != 0) continue;
    const std::size_t open = line.find_first_of("<\"", kw + 7);
    if (open == std::string::npos) continue;
    const std::size_t close = line.find(line[open] == '<' ? '>' : '"', open + 1);
    if (close == std::string::npos) continue;
    out.push_back({line.substr(open + 1, close - open - 1), line[open] == '<', n});
  }
  return out;
}

// The link lines of a module's CMakeLists.txt (comments may name what is forbidden).
std::string LinkLinesOf(const std::string& module) {
  std::ifstream in(fs::path(heed::test::SourceDir()) / module / "CMakeLists.txt");
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("target_link_libraries") != std::string::npos) text += line + "\n";
  return text;
}

// An include is allowed when it is OpenCV, Eigen, the tracker's own, common/'s or a standard
// header.
bool Allowed(const std::string& target, bool angle) {
  if (!angle) return target.rfind("heed/tracker/", 0) == 0 || target.rfind("heed/common/", 0) == 0;
  if (target.rfind("opencv2/", 0) == 0 || target.rfind("Eigen/", 0) == 0) return true;
  return IsStandardHeader(target);
}

TEST(Boundary, FindsTheTrackerSources) {
  const auto files = TrackerSources();
  EXPECT_GE(files.size(), 10u);
}

TEST(Boundary, TrackerIncludesOnlyOpenCvEigenAndStd) {
  const std::vector<std::string> forbidden = {"heed/sim",     "heed/hw", "heed/hardware", "heed/io",
                                              "heed/scoring", "GL/",     "osmesa",        "assimp",
                                              "libusb",       "dc1394",  "glm/"};
  int includes = 0;
  for (const fs::path& file : TrackerSources()) {
    for (const Include& inc : IncludesOf(file)) {
      ++includes;
      const std::string where = file.string() + ":" + std::to_string(inc.line) + ": " + inc.target;
      for (const std::string& f : forbidden)
        EXPECT_EQ(inc.target.find(f), std::string::npos) << "forbidden include " << where;
      EXPECT_TRUE(Allowed(inc.target, inc.angle)) << "include outside OpenCV/Eigen/std " << where;
    }
  }
  EXPECT_GT(includes, 20);
}

TEST(Boundary, TrackerLinksOnlyOpenCvAndEigen) {
  const std::string text = LinkLinesOf("tracker");
  ASSERT_FALSE(text.empty());
  for (const char* lib :
       {"OSMesa", "osmesa", "assimp", "usb-1.0", "dc1394", "OpenGL", "heed_sim", "heed_hardware"})
    EXPECT_EQ(text.find(lib), std::string::npos) << lib;
  // Of the project's own libraries, only the header-only heed_common.
  std::string rest = text;
  for (const std::string own : {"heed_tracker", "heed_common"})
    for (std::size_t at; (at = rest.find(own)) != std::string::npos;) rest.erase(at, own.size());
  EXPECT_EQ(rest.find("heed_"), std::string::npos) << text;
}

// What tracker/ may use of common/ keeps the boundary: standard headers only, nothing linked.
TEST(Boundary, CommonIsStandardLibraryOnly) {
  const auto files = SourcesOf("common");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    for (const Include& inc : IncludesOf(file)) {
      const bool ok =
          inc.angle ? IsStandardHeader(inc.target) : inc.target.rfind("heed/common/", 0) == 0;
      EXPECT_TRUE(ok) << file.string() << ":" << inc.line << ": " << inc.target;
    }
  }
  EXPECT_EQ(LinkLinesOf("common"), "");
}

}  // namespace boundary_test
