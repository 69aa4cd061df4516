// SPDX-License-Identifier: MIT
#include "stirdem/output/mesh_writer.hpp"

#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Exporter.hpp>
#include <string_view>

#include "stirdem/core/error.hpp"
#include "stirdem/output/file_text.hpp"

namespace stirdem {

namespace {

// Assimp's exporter in the format `format_id` ("stlb", "stl"); `what` names the output in an
// error.
std::string exported_stl(const SurfaceMesh& mesh, const char* format_id, const std::string& what) {
  // A scene of one mesh in one node with one material, as the exporter needs; the scene's
  // destructor frees what is given it (allocated with new, as Assimp's own importers do).
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh& m = *scene.mMeshes[0];
  m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m.mNumVertices = static_cast<unsigned>(mesh.points_m.size());
  m.mVertices = new aiVector3D[m.mNumVertices];
  for (unsigned v = 0; v < m.mNumVertices; ++v)
    m.mVertices[v] = aiVector3D(static_cast<ai_real>(mesh.points_m[v].x),
                                static_cast<ai_real>(mesh.points_m[v].y),
                                static_cast<ai_real>(mesh.points_m[v].z));
  m.mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m.mFaces = new aiFace[m.mNumFaces];
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    m.mFaces[f].mNumIndices = 3;
    m.mFaces[f].mIndices =
        new unsigned[3]{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, format_id);
  if (blob == nullptr)
    throw std::runtime_error(
        fmt::format("{}: the STL exporter failed ({})", what, exporter.GetErrorString()));
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace

void write_stl(const std::filesystem::path& path, const SurfaceMesh& mesh) {
  write_whole_file(path, exported_stl(mesh, "stlb", path.string()));
}

std::string ascii_stl(const SurfaceMesh& mesh) {
  return exported_stl(mesh, "stl", "ASCII STL");
}

}  // namespace stirdem
