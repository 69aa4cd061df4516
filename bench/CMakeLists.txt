add_executable(stirdem-bench-box micro/box_benchmark.cpp)
target_link_libraries(stirdem-bench-box PRIVATE stirdem::core benchmark::benchmark stirdem_warnings)

add_executable(stirdem-bench mill/mill_benchmark.cpp)
target_link_libraries(stirdem-bench PRIVATE stirdem::core CLI11::CLI11 stirdem_warnings)
target_compile_definitions(stirdem-bench PRIVATE STIRDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
