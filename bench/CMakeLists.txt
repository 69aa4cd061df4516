add_executable(stirdem-bench-box micro/box_benchmark.cpp)
target_link_libraries(stirdem-bench-box PRIVATE stirdem::core benchmark::benchmark stirdem_warnings)
