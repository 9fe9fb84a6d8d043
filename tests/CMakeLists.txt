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

# One GoogleTest executable per *_test.cc file, so a module's tests build and run on their own.
# heed_add_tests(MODULE LIBS...) picks up tests/MODULE/*_test.cc.
function(heed_add_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(target ${module}_${name})
    # The command-line tests run whole scenarios (5 to 25 s each): `ctest -j` starts them early
    # (with the scenarios, tests/scenarios) so no long test is left running alone at the end.
    set(cost 0)
    if(target MATCHES "^tools_(cli|replay)_test$")
      set(cost 15)
    elseif(target STREQUAL "app_sim_batch_test")
      set(cost 10)  # 9 scenario runs of 5 frames, through the heed binary
    endif()
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${ARGN} heed_test_support GTest::gtest GTest::gmock
                                            GTest::gtest_main)
    heed_use_test_pch(${target})
    gtest_discover_tests(${target} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         PROPERTIES ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache"
                                    COST ${cost})
  endforeach()
endfunction()

heed_add_tests(common heed_common)
heed_add_tests(tracker heed_tracker opencv_imgcodecs)  # tests read images; the library does not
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
      target_compile_definitions(app_sim_batch_test PRIVATE HEED_BINARY="$<TARGET_FILE:heed>")
      add_dependencies(app_sim_batch_test heed)
    endif()
  endif()
endif()
if(TARGET heed_view)
  heed_add_tests(tools heed_view)
  if(TARGET heed-view)
    target_compile_definitions(tools_view_test PRIVATE HEED_VIEWER="$<TARGET_FILE:heed-view>")
    add_dependencies(tools_view_test heed-view)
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
