// tracker/ may include only OpenCV, Eigen, the C++ standard library and its own headers
// (no simulator, hardware, GL, assimp, libusb, dc1394): scans every tracker source file.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> TrackerSources() {
  std::vector<fs::path> files;
  const fs::path root = fs::path(HEED_SOURCE_DIR) / "tracker";
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cc" || ext == ".hpp" || ext == ".cpp"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// An include is allowed when it is OpenCV, Eigen, the tracker's own or a standard header.
bool Allowed(const std::string& target, bool angle) {
  if (!angle) return target.rfind("heed/tracker/", 0) == 0;
  if (target.rfind("opencv2/", 0) == 0 || target.rfind("Eigen/", 0) == 0) return true;
  // Standard library headers have no extension and no directory.
  return !target.empty() && std::all_of(target.begin(), target.end(),
                                        [](char c) { return c == '_' || std::islower(c); });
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
      ++includes;
      const bool angle = line[open] == '<';
      const std::string target = line.substr(open + 1, close - open - 1);
      const std::string where = file.string() + ":" + std::to_string(n) + ": " + target;
      for (const std::string& f : forbidden)
        EXPECT_EQ(target.find(f), std::string::npos) << "forbidden include " << where;
      EXPECT_TRUE(Allowed(target, angle)) << "include outside OpenCV/Eigen/std " << where;
    }
  }
  EXPECT_GT(includes, 20);
}

TEST(Boundary, TrackerLinksOnlyOpenCvAndEigen) {
  std::ifstream in(fs::path(HEED_SOURCE_DIR) / "tracker" / "CMakeLists.txt");
  // Only the link lines count (comments may name what is forbidden).
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("target_link_libraries") != std::string::npos) text += line + "\n";
  ASSERT_FALSE(text.empty());
  for (const char* lib :
       {"OSMesa", "osmesa", "assimp", "usb-1.0", "dc1394", "OpenGL", "heed_sim", "heed_hardware"})
    EXPECT_EQ(text.find(lib), std::string::npos) << lib;
}

}  // namespace
