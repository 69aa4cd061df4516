// SPDX-License-Identifier: MIT
#include "stirdem/case/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/geometry/contact_mesh.hpp"

namespace stirdem {

namespace {

bool ends_with_stl(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".stl";
}

// A binary STL is an 80-byte header, a 32-bit triangle count and 50 bytes per triangle; Assimp
// says only that it cannot tell the format of one whose size disagrees, so this says how.
void check_binary_stl_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, sizeof head);
  const std::streamsize got = in.gcount();
  const std::uintmax_t size = std::filesystem::file_size(path);
  std::size_t start = 0;
  while (start < static_cast<std::size_t>(got) &&
         std::isspace(static_cast<unsigned char>(head[start])))
    ++start;
  const bool says_ascii = got >= 5 && std::strncmp(head + start, "solid", 5) == 0;
  if (got < 84) {
    if (says_ascii) return;  // (a short ASCII file: Assimp's parser speaks for it)
    throw InputError(
        fmt::format("{}: {} bytes is too short for a binary STL (an 84-byte header "
                    "and 50 bytes per triangle) and it does not start as an ASCII "
                    "one (\"solid\")",
                    path, size));
  }
  std::uint32_t count = 0;
  std::memcpy(&count, head + 80, 4);  // (little-endian, as the format and this machine are)
  const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(count);
  if (size == expected || says_ascii) return;
  throw InputError(fmt::format(
      "{}: a binary STL whose header counts {} triangles must be {} bytes long, it is {} ({})",
      path, count, expected, size,
      size < expected ? "truncated?" : "more bytes than its triangles"));
}

}  // namespace

SurfaceMesh read_mesh_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: no such mesh file", path));
  if (ends_with_stl(path)) check_binary_stl_size(path);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr)
    throw InputError(
        fmt::format("{}: not a mesh file Assimp can read ({})", path, importer.GetErrorString()));
  SurfaceMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(mesh.points_m.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v)
      mesh.points_m.push_back({part.mVertices[v].x, part.mVertices[v].y, part.mVertices[v].z});
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // (points and lines: no surface)
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (const std::string problem = mesh_problem(mesh); !problem.empty())
    throw InputError(fmt::format("{}: {}", path, problem));
  return mesh;
}

SurfaceMesh placed(SurfaceMesh mesh, const MeshPlacement& how) {
  const double rx = how.rotation_deg.x * pi / 180.0, ry = how.rotation_deg.y * pi / 180.0,
               rz = how.rotation_deg.z * pi / 180.0;
  for (Vec3& x : mesh.points_m) {
    Vec3 p = x * how.scale;
    p = rotate_about(p, {1, 0, 0}, rx);
    p = rotate_about(p, {0, 1, 0}, ry);
    p = rotate_about(p, {0, 0, 1}, rz);
    x = p + how.translation_m;
  }
  return mesh;
}

double metres_per_unit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "mm") return 1e-3;
  if (unit == "cm") return 1e-2;
  if (unit == "in") return 0.0254;
  return 0.0;
}

}  // namespace stirdem
