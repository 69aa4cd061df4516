add_library(stirdem_core
  stirdem/core/error.cpp
  stirdem/particles/particle_store.cpp
  stirdem/geometry/shape.cpp
  stirdem/contact/contact_model.cpp
  stirdem/neighbor/cell_grid.cpp
  stirdem/dynamics/time_step.cpp
  stirdem/sim/simulation.cpp
)
add_library(stirdem::core ALIAS stirdem_core)
target_include_directories(stirdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stirdem_core
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE stirdem_warnings)
