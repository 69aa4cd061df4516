add_library(stirdem_core
  stirdem/core/error.cpp
  stirdem/case/option_table.cpp
  stirdem/case/case_schema.cpp
  stirdem/case/case_reader.cpp
  stirdem/case/scene_case.cpp
  stirdem/case/mill_case.cpp
  stirdem/case/legacy_input.cpp
  stirdem/geometry/pin_mill.cpp
  stirdem/particles/charge.cpp
  stirdem/particles/particle_store.cpp
  stirdem/geometry/shape.cpp
  stirdem/contact/contact_model.cpp
  stirdem/neighbor/cell_grid.cpp
  stirdem/dynamics/time_step.cpp
  stirdem/sim/simulation.cpp
  stirdem/sim/scene_run.cpp
  stirdem/sim/mill_run.cpp
  stirdem/analyze/statistics.cpp
  stirdem/analyze/power_sampler.cpp
  stirdem/analyze/spectra.cpp
  stirdem/output/vtk_frames.cpp
  stirdem/output/figures.cpp
  stirdem/lab/table.cpp
  stirdem/lab/fit.cpp
  stirdem/lab/mill_log.cpp
  stirdem/lab/sieve.cpp
  stirdem/lab/wear.cpp
  stirdem/analyze/recorders.cpp
  stirdem/output/run_directory.cpp
  stirdem/output/csv_writer.cpp
)
add_library(stirdem::core ALIAS stirdem_core)
target_include_directories(stirdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CSV_INCLUDE_DIR})
target_compile_definitions(stirdem_core
  PRIVATE STIRDEM_FIGURES_SCRIPT="${PROJECT_SOURCE_DIR}/python/stirdem_figures.py")
target_link_libraries(stirdem_core
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${CSV_LIBRARY}
  PRIVATE stirdem_warnings)

file(READ ${PROJECT_SOURCE_DIR}/examples/05_lab_mill_demo/case.toml DEFAULT_CASE_TOML)
configure_file(cli/default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/examples/05_lab_mill_demo/case.toml)

add_executable(stirdem cli/main.cpp cli/run_command.cpp cli/check_command.cpp
               cli/convert_command.cpp cli/lab_command.cpp cli/compare_command.cpp
               ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp)
target_include_directories(stirdem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stirdem PRIVATE stirdem::core CLI11::CLI11 stirdem_warnings)
