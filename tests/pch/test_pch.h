// The headers that most test files include, compiled once for all of them (tests/CMakeLists.txt,
// HEED_TEST_PCH): GoogleTest, gMock, OpenCV's core and imgproc and Eigen take most of a test
// file's compilation when each file parses them anew. Kept to these: a larger header (with
// nlohmann-json and more of the standard library) made the files that reuse it slower to compile
// than this one, as each compilation loads the whole of it.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
