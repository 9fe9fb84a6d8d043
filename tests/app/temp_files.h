#pragma once
// Scratch folders and file reading for the application's tests.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace heed::app::testing {

/// An empty folder in the system's temp directory, named after the test.
inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("heed_app_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace heed::app::testing
