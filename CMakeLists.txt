cmake_minimum_required(VERSION 3.25)
project(heed VERSION 0.1.0 LANGUAGES C CXX)

# heed: a head tracker for a stereo camera on a pan/tilt unit (Cogniron D3.3.1, section 2),
# a software-rendered simulator of that rig, hardware backends, and scenario scoring.
#
# Module boundaries (see README.md, "Architecture"):
#   tracker/   the seed's tracker; OpenCV + Eigen only; defines the ports (frame, camera, pan/tilt)
#   io/        session folders, JSON and MOTChallenge writers (tracker types + nlohmann-json)
#   scoring/   tracking and interest metrics (knows neither the simulator nor tracker internals)
#   sim/       OSMesa renderer, animated humans (assimp), simulated pan/tilt, ground truth
#   hardware/  MEGA-DCS (libdc1394), UVC stereo, TrackerPod (libusb), PTU-D46 (serial)
#   loop/      the one loop (camera -> tracker -> pan/tilt) and its sinks, the run scorer
#   app/       the application: run, replay, live, batch, ... as compositions of the loop
#   tools/     the `heed` command line (wiring only: options, then one app/ call) and the viewer

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HEED_BUILD_SIM "Build the OSMesa simulator (sim/)" ON)
option(HEED_BUILD_HARDWARE "Build the hardware backends (hardware/)" ON)
option(HEED_BUILD_TESTS "Build the unit tests" ON)
option(HEED_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(HEED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEED_WERROR "Treat warnings as errors" OFF)
option(HEED_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments everything)" OFF)

# ccache, when installed, makes rebuilds and builds of other checkouts of the same sources cheap.
find_program(HEED_CCACHE ccache)
# The sloppiness lets ccache cache the compilations that use the tests' precompiled header
# (tests/CMakeLists.txt); without it every one of them would miss.
if(HEED_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(HEED_CCACHE_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${HEED_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${HEED_CCACHE_LAUNCHER})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HEED_CCACHE_LAUNCHER})
endif()

# lld links a test executable in about a seventh of the CPU time of the default ld.bfd (0.19 s
# against 1.39 s here), and the build links 82 executables. ld.bfd when lld is absent.
option(HEED_USE_LLD "Link with lld when the compiler accepts -fuse-ld=lld" ON)
if(HEED_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" HEED_HAVE_LLD)
  if(HEED_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# A unity build compiles each library's sources in batches of 8 (CMake's UNITY_BUILD): the
# OpenCV, Eigen and nlohmann-json headers are parsed once a batch instead of once a file, about a
# third of the CPU time of a build from scratch (the tracker library: 15.7 against 47.6 CPU s).
# tools/dev.sh turns it on for its builds; off, each file compiles alone (incremental builds
# recompile one file, and a missing #include shows).
option(HEED_UNITY_BUILD "Compile each target's sources in batches (CMake UNITY_BUILD)" OFF)
set(CMAKE_UNITY_BUILD ${HEED_UNITY_BUILD})

add_compile_options(-Wall -Wextra)
if(HEED_WERROR)
  add_compile_options(-Werror)
endif()
if(HEED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(HEED_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEED_BUILD_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer, and UBSan's "
                        "float-cast-overflow check, which gcc lacks")
  endif()
  # -gline-tables-only: file and line in every sanitizer and libFuzzer stack trace, at a fraction
  # of the compile and link time of full debug information (-g).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# Only the OpenCV components used: highgui/viz would pull libGL into binaries that use OSMesa.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d objdetect dnn videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

set(HEED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "heed's data folder")

enable_testing()
if(HEED_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(HEED_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(common)
add_subdirectory(tracker)
add_subdirectory(io)
add_subdirectory(mcap)
add_subdirectory(scoring)
add_subdirectory(scenes)
if(HEED_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(HEED_BUILD_HARDWARE)
  add_subdirectory(hardware)
endif()
add_subdirectory(loop)
add_subdirectory(tools)
add_subdirectory(app)
if(HEED_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HEED_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# One target that builds the targets listed in HEED_BUILD_GROUP (tools/dev.sh's sanitizer step
# passes its test executables and heed_fuzzers): a single make goal, built in parallel, where
# several `--target`s are built one after another (the generated Makefile is .NOTPARALLEL).
set(HEED_BUILD_GROUP "" CACHE STRING "Targets built by the heed_build_group target")
if(HEED_BUILD_GROUP)
  add_custom_target(heed_build_group)
  add_dependencies(heed_build_group ${HEED_BUILD_GROUP})
endif()
