// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>

#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// One frame of the particles for ParaView: legacy VTK polydata (points with radius, material
// and velocity), written whole.
void write_vtk_frame(const std::filesystem::path& path, const Simulation& sim);

}  // namespace stirdem
