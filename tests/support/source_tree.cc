#include "source_tree.h"

namespace heed::test {

const std::string& SourceDir() {
  static const std::string dir = HEED_SOURCE_DIR;
  return dir;
}

std::string TestDataDir() { return SourceDir() + "/tests/data"; }

}  // namespace heed::test
