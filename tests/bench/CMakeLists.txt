# Google Benchmark binaries; run by hand or by tools/dev.sh bench, never timed inside unit tests.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  # Each benchmark names the heed libraries it needs in tests/bench/libs/<name>.cmake.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.libs)
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.libs libs)
    target_link_libraries(${name} PRIVATE ${libs})
  endif()
endforeach()
