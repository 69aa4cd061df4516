add_executable(stirdem-bench-box micro/box_benchmark.cpp)
target_link_libraries(stirdem-bench-box PRIVATE stirdem::app benchmark::benchmark stirdem_warnings)

add_executable(stirdem-bench-fluid micro/fluid_benchmark.cpp)
target_link_libraries(stirdem-bench-fluid PRIVATE stirdem::model benchmark::benchmark stirdem_warnings)

add_executable(stirdem-bench mill/mill_benchmark.cpp)
target_link_libraries(stirdem-bench PRIVATE stirdem::app CLI11::CLI11 stirdem_warnings)
target_compile_definitions(stirdem-bench PRIVATE STIRDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The benchmark runs, end to end: a 1,000-bead mill prepared into the build tree, timed side by
# side with itself on 1 and 2 threads, as JSON. (A smoke test: it asserts no speed.)
if(STIRDEM_BUILD_TESTS)
  add_test(NAME bench.mill_runs
           COMMAND stirdem-bench --cache ${CMAKE_CURRENT_BINARY_DIR}/bench-cache --sizes 1000
                   --threads 1,2 --particle-steps 1e5 --repeat 2 --warmup 10 --side-by-side --json)
  set_tests_properties(bench.mill_runs PROPERTIES
                       PASS_REGULAR_EXPRESSION "\"particle_steps_per_second\": [0-9.e+]+"
                       FAIL_REGULAR_EXPRESSION "error|stirdem-bench:")
  # --state: a short run of the small pin mill, then its final state timed beside nothing else.
  add_test(NAME bench.state_of_a_run_made
           COMMAND stirdem run ${PROJECT_SOURCE_DIR}/examples/08_small_pin_mill/case.toml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/state-run --overwrite
                   --set run.settle_max_s=0.05 --set run.soft_spin_up_revolutions=0.1
                   --set run.rise_revolutions=0.05 --set run.spin_up_revolutions=0.05
                   --set run.sampling_revolutions=0.05)
  set_tests_properties(bench.state_of_a_run_made PROPERTIES FIXTURES_SETUP bench_state)
  add_test(NAME bench.state_of_a_run_runs
           COMMAND stirdem-bench --sizes 0 --state ${CMAKE_CURRENT_BINARY_DIR}/state-run/checkpoint.bin
                   --threads 1 --particle-steps 1e5 --repeat 2 --warmup 10 --json)
  set_tests_properties(bench.state_of_a_run_runs PROPERTIES
                       FIXTURES_REQUIRED bench_state
                       PASS_REGULAR_EXPRESSION "\"grow\": \"a run's state\""
                       FAIL_REGULAR_EXPRESSION "error|stirdem-bench:")
endif()
