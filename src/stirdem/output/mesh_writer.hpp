// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>

#include "stirdem/geometry/triangles.hpp"

namespace stirdem {

// The triangles as a binary STL (through Assimp's exporter, the library that reads them back),
// written whole.
void write_stl(const std::filesystem::path& path, const SurfaceMesh& mesh);
// The same as an ASCII STL's text, for readers that take no other (LIGGGHTS).
std::string ascii_stl(const SurfaceMesh& mesh);

}  // namespace stirdem
