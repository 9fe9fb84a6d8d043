# One precompiled header (tests/pch/test_pch.h) that every test executable reuses: the
# GoogleTest, gMock, OpenCV and Eigen headers are parsed once, not once per test file.
option(HEED_TEST_PCH "Test executables reuse one precompiled header" ON)
if(HEED_TEST_PCH)
  add_library(heed_test_pch OBJECT pch/test_pch.cc)
  target_link_libraries(heed_test_pch PRIVATE GTest::gtest GTest::gmock opencv_core opencv_imgproc
                                              Eigen3::Eigen)
  target_precompile_headers(heed_test_pch PRIVATE pch/test_pch.h)
endif()
# The source tree's path for the tests (tests/support/source_tree.h), compiled once: the test
# files' command lines carry no absolute path, so other checkouts hit ccache on them.
add_library(heed_test_support STATIC support/source_tree.cc)
target_include_directories(heed_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(heed_test_support PRIVATE HEED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(heed_use_test_pch target)
  if(HEED_TEST_PCH)
    target_precompile_headers(${target} REUSE_FROM heed_test_pch)
    target_link_libraries(${target} PRIVATE opencv_core opencv_imgproc Eigen3::Eigen)
  endif()
endfunction()

# One GoogleTest executable per module, MODULE_tests, from tests/MODULE/*_test.cc: with
# HEED_UNITY_BUILD its files compile in batches of 8, so the code they share (GoogleTest's
# macros, the OpenCV, Eigen and standard library templates they use) is instantiated and
# optimised once a batch rather than once a file, and one executable is linked a module (the
# tracker's 21 test files: 73 CPU s against 108 s one executable a file, with 7 of them still
# compiled alone). A test file's helpers live in a namespace named after the file (search_test,
# ...), as the files of a batch share one translation unit. A file that must run alone (a
# device preload, one process for a shared fixture) gets its own executable
# (heed_add_test_executable, tests/hardware). Each test case is still its own CTest entry,
# MODULE.Suite.Name. COST, for a module whose cases run scenarios or the heed binary: `ctest -j`
# starts them early (with the scenarios, tests/scenarios), so no long test is left running
# alone at the end.
function(heed_add_test_executable target)
  cmake_parse_arguments(arg "" "PREFIX;COST" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LIBS} heed_test_support GTest::gtest GTest::gmock
                                          GTest::gtest_main)
  heed_use_test_pch(${target})
  if(NOT arg_COST)
    set(arg_COST 0)
  endif()
  gtest_discover_tests(${target} TEST_PREFIX "${arg_PREFIX}." DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache"
                                  COST ${arg_COST})
endfunction()

# heed_add_tests(MODULE LIBS... [ALONE FILE... ALONE_LIBS LIB...]): MODULE_tests from
# tests/MODULE/*_test.cc linked with LIBS; each FILE listed after ALONE (a name without .cc) gets
# its own executable, MODULE_FILE, linked with LIBS and ALONE_LIBS as well. That keeps a library
# that costs every test process its load time out of the tests that do not use it: OpenCV's image
# codecs bring about 120 more shared libraries (GDAL and its dependencies on Debian), 0.12 CPU s
# at the start of each process against 0.01, and every test case is a process.
function(heed_add_tests module)
  cmake_parse_arguments(arg "" "" "ALONE;ALONE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  set(cost 0)
  if(module STREQUAL "app_sim")
    set(cost 10)  # scenario runs of a few frames, through the heed binary
  endif()
  foreach(name ${arg_ALONE})
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/${module}/${name}.cc)
    list(REMOVE_ITEM sources ${source})
    heed_add_test_executable(${module}_${name} PREFIX ${module} COST ${cost} SOURCES ${source}
                             LIBS ${arg_UNPARSED_ARGUMENTS} ${arg_ALONE_LIBS})
  endforeach()
  heed_add_test_executable(${module}_tests PREFIX ${module} COST ${cost} SOURCES ${sources}
                           LIBS ${arg_UNPARSED_ARGUMENTS})
endfunction()

heed_add_tests(common heed_common)
# The face detector's tests read images (the library does not).
heed_add_tests(tracker heed_tracker ALONE face_detector_test ALONE_LIBS opencv_imgcodecs)
if(TARGET heed_io)
  heed_add_tests(io heed_io)
endif()
heed_add_tests(scenes heed_scenes)
if(TARGET heed_mcap)
  heed_add_tests(mcap heed_mcap heed_mcap_sink)
  add_subdirectory(mcap)  # the independent read-back (Node.js and @mcap/core)
endif()
if(TARGET heed_scoring)
  heed_add_tests(scoring heed_scoring)
endif()
if(TARGET heed_sim_humans)
  heed_add_tests(humans heed_sim_humans)
endif()
if(TARGET heed_sim)
  heed_add_tests(sim heed_sim)
endif()
if(HEED_BUILD_HARDWARE AND TARGET heed_hardware)
  add_subdirectory(hardware)
endif()
if(TARGET heed_sim_scenario)
  heed_add_tests(sim_scenario heed_sim_scenario)
endif()
if(TARGET heed_loop)
  heed_add_tests(loop heed_loop)
endif()
if(TARGET heed_app)
  heed_add_tests(app heed_app)
  if(TARGET heed_sim_scenario)
    heed_add_tests(app_sim heed_app)  # the application's tests that play a scenario
    if(TARGET heed)
      target_compile_definitions(app_sim_tests PRIVATE HEED_BINARY="$<TARGET_FILE:heed>")
      add_dependencies(app_sim_tests heed)
    endif()
  endif()
endif()
if(TARGET heed_view)
  heed_add_tests(tools heed_view)
  if(TARGET heed-view)
    target_compile_definitions(tools_tests PRIVATE HEED_VIEWER="$<TARGET_FILE:heed-view>")
    add_dependencies(tools_tests heed-view)
    if(TARGET heed)
      # The window itself, in a virtual X server (xvfb-run, installed by tools/setup.sh).
      add_test(NAME tools.live_view_under_xvfb
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/live_view_xvfb.sh $<TARGET_FILE:heed>
                       ${CMAKE_CURRENT_BINARY_DIR}/live_view_xvfb)
      set_tests_properties(tools.live_view_under_xvfb PROPERTIES TIMEOUT 120)
    endif()
  endif()
endif()
if(TARGET heed AND HEED_BUILD_HARDWARE AND TARGET heed_hardware)
  # The command line as a new user meets it (no scenario is run: about 20 short heed processes).
  add_test(NAME tools.command_line
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE:heed>
                   ${CMAKE_CURRENT_BINARY_DIR}/cli)
  set_tests_properties(tools.command_line PROPERTIES TIMEOUT 120 COST 5)
endif()
if(TARGET heed AND TARGET heed_sim)
  add_subdirectory(scenarios)
  # Each stop signal sent to the binary mid-run: exit 128 + signal, everything written.
  add_test(NAME tools.signals_end_runs_cleanly
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/signals_test.sh $<TARGET_FILE:heed>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/signals)
  set_tests_properties(tools.signals_end_runs_cleanly PROPERTIES TIMEOUT 300
      ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
  # Each kind of report in headless Chromium (tools/setup.sh installs chromium and nodejs):
  # three runs of 6 frames, then the browser.
  add_test(NAME tools.reports_in_a_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/browser_test.sh $<TARGET_FILE:heed>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(tools.reports_in_a_browser PROPERTIES TIMEOUT 300 COST 10
      ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
endif()
if(HEED_BUILD_BENCHMARKS)
  add_subdirectory(bench)
  if(TARGET heed_sim_scenario)
    add_subdirectory(soak)  # heed_soak: a benchmark, not a CTest test
  endif()
endif()
