#pragma once

#include <string>

namespace heed::test {

/// The heed source tree's root, as an absolute path (to read scenes/, tests/data/ or a module's
/// sources from a test). It lives in one small object file: an absolute path on every test
/// file's command line would make each checkout's compilations miss ccache.
const std::string& SourceDir();

/// tests/data under SourceDir(): the reproducers and fixtures the tests read.
std::string TestDataDir();

}  // namespace heed::test
