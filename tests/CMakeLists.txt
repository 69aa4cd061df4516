include(GoogleTest)

# One test executable per source file; each test case is registered with CTest.
function(stirdem_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE stirdem::core GTest::gtest_main stirdem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    STIRDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STIRDEM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    STIRDEM_EXECUTABLE="$<TARGET_FILE:stirdem>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  stirdem_add_test(${source})
endforeach()
