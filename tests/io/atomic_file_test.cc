// Whole files written atomically: the content arrives whole, an old file is replaced only by a
// complete new one, and a failure (a write refused as on a full disk, a folder that is missing,
// a target that cannot be replaced) leaves the old file and no temporary behind.
#include "heed/io/atomic_file.h"

#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::io {
namespace atomic_file_test {

namespace fs = std::filesystem;
using ::testing::ExitedWithCode;
using ::testing::HasSubstr;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("heed_atomic_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int FilesIn(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFileTest, WritesAndReplacesWholeFilesLeavingNoTemporary) {
  const fs::path dir = TempDir("replace");
  const std::string path = (dir / "metrics.json").string();
  WriteFileAtomically(path, "{\"a\": 1}\n");
  EXPECT_EQ(Read(path), "{\"a\": 1}\n");
  WriteFileAtomically(path, std::string(100000, 'x'));
  EXPECT_EQ(Read(path), std::string(100000, 'x'));
  WriteFileAtomically(path, "");
  EXPECT_EQ(Read(path), "");
  EXPECT_EQ(FilesIn(dir), 1);
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::others_read, fs::perms::others_read);
  fs::remove_all(dir);
}

TEST(AtomicFileTest, FailuresNameThePathAndLeaveTheOldFile) {
  const fs::path dir = TempDir("fail");
  try {
    WriteFileAtomically((dir / "missing" / "summary.json").string(), "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing/summary.json: cannot write: No such file"));
  }
  fs::create_directories(dir / "session.json" / "inside");  // a folder where the file should be
  try {
    WriteFileAtomically((dir / "session.json").string(), "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("session.json: cannot replace"));
  }
  EXPECT_TRUE(fs::is_directory(dir / "session.json" / "inside"));
  EXPECT_EQ(FilesIn(dir), 1);  // no temporary left
  fs::remove_all(dir);
}

// A write the system refuses part-way, as on a full disk: RLIMIT_FSIZE makes every write beyond
// 1000 bytes fail (EFBIG), in a child process so the limit stays there. Exits 0 when the error
// came and the old file and the folder are as they were.
[[noreturn]] void WriteBeyondTheLimit(const fs::path& dir, const std::string& path) {
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = 1000;
  setrlimit(RLIMIT_FSIZE, &limit);
  try {
    WriteFileAtomically(path, std::string(5000, 'n'));
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::exit(Read(path) == "old\n" && FilesIn(dir) == 1 ? 0 : 1);
  }
  std::exit(2);
}

TEST(AtomicFileTest, AWriteRefusedPartWayLeavesTheOldFileWhole) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const fs::path dir = TempDir("full");
  const std::string path = (dir / "metrics.json").string();
  WriteFileAtomically(path, "old\n");
  EXPECT_EXIT(WriteBeyondTheLimit(dir, path), ExitedWithCode(0),
              "metrics.json: cannot write: File too large");
  EXPECT_EQ(Read(path), "old\n");
  fs::remove_all(dir);
}

}  // namespace atomic_file_test
}  // namespace heed::io
