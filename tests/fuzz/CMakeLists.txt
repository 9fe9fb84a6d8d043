# libFuzzer targets, one per input format heed reads (README.md, "Hardening"). Built only with
# -DHEED_BUILD_FUZZ=ON and clang, which then instruments the whole build (top CMakeLists.txt);
# `tools/dev.sh fuzz [SECONDS]` configures build-fuzz/ and runs each target on its seed corpus
# (corpus/NAME/) with its dictionary (dict/NAME.dict).
function(heed_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY HEED_FUZZERS ${name})
  # The committed corpus (seeds and the inputs found so far) replayed once: a regression test.
  string(REGEX REPLACE "^fuzz_" "" corpus ${name})
  add_test(NAME fuzz.${corpus}
           COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
endfunction()

heed_add_fuzzer(fuzz_scenario heed_scenes)
heed_add_fuzzer(fuzz_session heed_io)
heed_add_fuzzer(fuzz_mot heed_scoring)
heed_add_fuzzer(fuzz_view_stream heed_view)
if(TARGET heed_hardware)
  heed_add_fuzzer(fuzz_svs_ini heed_hardware)
  heed_add_fuzzer(fuzz_stereo_calibration heed_hardware)
  heed_add_fuzzer(fuzz_trackerpod_reply heed_hardware)
  heed_add_fuzzer(fuzz_ptu46_reply heed_hardware)
  target_include_directories(fuzz_ptu46_reply PRIVATE ${PROJECT_SOURCE_DIR}/hardware/src)
endif()
get_property(heed_fuzzers GLOBAL PROPERTY HEED_FUZZERS)
add_custom_target(heed_fuzzers DEPENDS ${heed_fuzzers})
