// SPDX-License-Identifier: MIT
#include "stirdem/case/mesh_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "stirdem/core/error.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

struct Facet {
  float n[3], a[3], b[3], c[3];
};
const Facet kSquare[2] = {{{0, 0, 1}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}},
                          {{0, 0, 1}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};

std::string binary_stl(const std::vector<Facet>& facets, std::uint32_t count) {
  std::string b(80, ' ');
  b.append(reinterpret_cast<const char*>(&count), 4);
  for (const Facet& f : facets) {
    b.append(reinterpret_cast<const char*>(&f), 48);
    b.append(2, '\0');
  }
  return b;
}

class MeshFile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  std::string error_of(const std::string& path) {
    try {
      read_mesh_file(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stirdem_mesh_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MeshFile, ReadsBinaryAndAsciiStl) {
  const SurfaceMesh bin =
      read_mesh_file(write("square.stl", binary_stl({kSquare[0], kSquare[1]}, 2)));
  EXPECT_EQ(bin.triangles.size(), 2u);
  EXPECT_EQ(bin.points_m.size(), 4u);  // (shared vertices joined)
  EXPECT_NEAR(bin.area_m2(), 1.0, 1e-12);
  const SurfaceMesh ascii =
      read_mesh_file(write("t.stl",
                           "solid t\n facet normal 0 0 1\n  outer loop\n"
                           "   vertex 0 0 0\n   vertex 2 0 0\n   vertex 0 2 0\n"
                           "  endloop\n endfacet\nendsolid t\n"));
  ASSERT_EQ(ascii.triangles.size(), 1u);
  EXPECT_NEAR(ascii.area_m2(), 2.0, 1e-12);
}

TEST_F(MeshFile, RefusesMalformedFilesInOneLine) {
  const std::string ok = binary_stl({kSquare[0], kSquare[1]}, 2);
  struct Case {
    std::string name, bytes, says;
  };
  Facet nan_facet = kSquare[0];
  nan_facet.a[1] = std::nanf("");
  Facet flat = kSquare[0];
  std::memcpy(flat.c, flat.b, sizeof flat.c);
  const Case cases[] = {
      {"truncated.stl", ok.substr(0, ok.size() - 20),
       "header counts 2 triangles must be 184 bytes long, it is 164"},
      {"count.stl", binary_stl({kSquare[0], kSquare[1]}, 3), "counts 3 triangles"},
      {"nan.stl", binary_stl({nan_facet, kSquare[1]}, 2), "is not a finite point"},
      {"sliver.stl", binary_stl({kSquare[1], flat}, 2), "triangle 2 has no area"},
      {"short.stl", "abc", "too short for a binary STL"},
      {"garbage.stl", "solid nothing here but words and more words\n",
       "not a mesh file Assimp can read"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c.name, c.bytes);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(path + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(error_of((dir_ / "missing.stl").string()).find("no such mesh file"), std::string::npos);
}

TEST(MeshPlacement, ScalesTurnsThenMoves) {
  SurfaceMesh m;
  m.points_m = {{1000, 0, 0}};
  MeshPlacement how;
  how.scale = metres_per_unit("mm");
  how.rotation_deg = {0, 0, 90};
  how.translation_m = {0, 0, 0.5};
  const Vec3 x = placed(m, how).points_m[0];
  EXPECT_NEAR(x.x, 0.0, 1e-15);
  EXPECT_NEAR(x.y, 1.0, 1e-15);
  EXPECT_NEAR(x.z, 0.5, 1e-15);
  EXPECT_EQ(metres_per_unit("furlong"), 0.0);
}

}  // namespace
}  // namespace stirdem
