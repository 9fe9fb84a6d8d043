# The independent read-back of heed's MCAP files: Node.js and @mcap/core, installed by
# tools/setup.sh into tests/mcap/reader/node_modules (test time only). Fails when they are missing.
# It records a scenario run, so it needs the simulator.
if(TARGET heed AND TARGET heed_sim_scenario)
  add_test(NAME mcap.read_back_with_mcap_core
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/read_back_test.sh $<TARGET_FILE:heed>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/read_back)
  set_tests_properties(mcap.read_back_with_mcap_core PROPERTIES TIMEOUT 300
                       ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
endif()
