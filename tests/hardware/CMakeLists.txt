# Hardware backend tests, all without the devices: one GoogleTest executable, hardware_tests,
# for the *_test.cc files that need nothing special, and one each for those that do:
# *_umockdev_test.cc run under umockdev-wrapper (LD_PRELOAD) as ONE ctest entry each; they fail
# (never skip) when the preload is missing, and any "[  SKIPPED ]" in their output fails them.
# calibrate_test is one ctest entry too (it shares one calibration across its cases), and
# calibrate_cli_test runs the heed binary.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HEED_HW_TEST_USB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HEED_HW_TEST_UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
find_program(HEED_UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)

set(hardware_test_libs heed_hardware opencv_videoio opencv_imgcodecs)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
set(shared_sources "")
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  set(target hardware_${name})
  if(name MATCHES "_umockdev_test$")
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${hardware_test_libs} heed_test_support GTest::gtest
                                            GTest::gmock GTest::gtest_main
                                            PkgConfig::HEED_HW_TEST_UMOCKDEV PkgConfig::HEED_HW_TEST_USB)
    add_test(NAME hardware.${name}
             COMMAND ${HEED_UMOCKDEV_WRAPPER} $<TARGET_FILE:${target}>
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # ASan must otherwise come first in the preload list; leaks are checked elsewhere.
    set_tests_properties(hardware.${name} PROPERTIES
        ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0"
        FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\];not running under umockdev"
        TIMEOUT 120)
  elseif(name STREQUAL "calibrate_test")
    # One process for all its cases: the fixture detects the chessboards of the 13 real pairs
    # once (seconds of CPU) and every case reads that result.
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${hardware_test_libs} heed_test_support GTest::gtest
                                            GTest::gmock GTest::gtest_main)
    add_test(NAME hardware.${name} COMMAND ${target}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(hardware.${name} PROPERTIES FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                         COST 60)  # among the longest: start it with the scenarios
  elseif(name STREQUAL "calibrate_cli_test")
    # Each case calibrates from the real pairs (5 to 50 s): start them early.
    heed_add_test_executable(${target} PREFIX hardware COST 20 SOURCES ${source}
                             LIBS ${hardware_test_libs})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/hardware/src)
    continue()
  else()
    list(APPEND shared_sources ${source})
    continue()
  endif()
  heed_use_test_pch(${target})
  # Tests may use the library's internal headers (message texts).
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/hardware/src)
endforeach()
heed_add_test_executable(hardware_tests PREFIX hardware SOURCES ${shared_sources}
                         LIBS ${hardware_test_libs})
target_include_directories(hardware_tests PRIVATE ${PROJECT_SOURCE_DIR}/hardware/src)

# heed calibrate's command-line test runs the heed binary and writes a session with heed_io.
if(TARGET heed AND TARGET heed_io AND TARGET hardware_calibrate_cli_test)
  target_compile_definitions(hardware_calibrate_cli_test PRIVATE HEED_BINARY="$<TARGET_FILE:heed>")
  target_link_libraries(hardware_calibrate_cli_test PRIVATE heed_io)
  add_dependencies(hardware_calibrate_cli_test heed)
endif()
