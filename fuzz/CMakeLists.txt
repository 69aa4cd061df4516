# libFuzzer targets, one per reader (tests/support/fuzz_entries.hpp), built by the `fuzz`
# preset with clang; scripts/fuzz.sh runs them on the seed corpus (fuzz/seeds.txt).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): cmake --preset fuzz")
endif()
foreach(entry case_file legacy_input mill_log sieve_table wear_table)
  add_executable(fuzz_${entry} target.cpp)
  target_compile_definitions(fuzz_${entry} PRIVATE STIRDEM_FUZZ_ENTRY=${entry})
  target_include_directories(fuzz_${entry} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_${entry} PRIVATE stirdem::case stirdem::lab stirdem_warnings)
  target_link_options(fuzz_${entry} PRIVATE -fsanitize=fuzzer)
endforeach()
