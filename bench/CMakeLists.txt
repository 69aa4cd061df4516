add_executable(stirdem-bench-box micro/box_benchmark.cpp)
target_link_libraries(stirdem-bench-box PRIVATE stirdem::app benchmark::benchmark stirdem_warnings)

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
endif()
