# The soak benchmark (README.md, "Soak"): a long paced simulated run with memory sampled, and
# short_runs.sh, many short scenario runs of the heed binary. Run by tools/dev.sh soak, never
# by CTest.
find_package(CLI11 REQUIRED)
add_executable(heed_soak soak_main.cc)
target_link_libraries(heed_soak PRIVATE heed_loop heed_sim_scenario CLI11::CLI11)
