# Hardware backend tests, all without the devices. One GoogleTest executable per *_test.cc.
# *_umockdev_test.cc run under umockdev-wrapper (LD_PRELOAD) as ONE ctest entry each; they fail
# (never skip) when the preload is missing, and any "[  SKIPPED ]" in their output fails them.
# calibrate_test is one ctest entry too (it shares one calibration across its cases).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HEED_HW_TEST_USB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HEED_HW_TEST_UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
find_program(HEED_UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  set(target hardware_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE heed_hardware opencv_videoio opencv_imgcodecs
                                          heed_test_support GTest::gtest GTest::gmock
                                          GTest::gtest_main)
  heed_use_test_pch(${target})
  # Tests may use the library's internal headers (message texts).
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/hardware/src)
  if(name MATCHES "_umockdev_test$")
    target_link_libraries(${target} PRIVATE PkgConfig::HEED_HW_TEST_UMOCKDEV
                                            PkgConfig::HEED_HW_TEST_USB)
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
    add_test(NAME hardware.${name} COMMAND ${target}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(hardware.${name} PROPERTIES FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                         COST 60)  # among the longest: start it with the scenarios
  else()
    set(cost 0)
    if(name STREQUAL "calibrate_cli_test")
      set(cost 20)  # each case calibrates from the real pairs (5 to 50 s): start them early
    endif()
    gtest_discover_tests(${target} TEST_PREFIX "hardware." DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES COST ${cost})
  endif()
endforeach()

# heed calibrate's command-line test runs the heed binary and writes a session with heed_io.
if(TARGET heed AND TARGET heed_io AND TARGET hardware_calibrate_cli_test)
  target_compile_definitions(hardware_calibrate_cli_test PRIVATE HEED_BINARY="$<TARGET_FILE:heed>")
  target_link_libraries(hardware_calibrate_cli_test PRIVATE heed_io)
  add_dependencies(hardware_calibrate_cli_test heed)
endif()
