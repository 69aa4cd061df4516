// SPDX-License-Identifier: MIT
// `stirdem geometry`, and a mill whose stirrer is a mesh: the small pin mill's stirrer written
// as STL and read back as the stirrer.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stirdem/case/mesh_file.hpp"
#include "stirdem/geometry/contact_mesh.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

const char* kPins = R"([stirrer]
shaft_diameter_m = 0.010
shaft_length_m = 0.055
pin_count = 2
pin_diameter_m = 0.006
pin_length_m = 0.044
first_pin_from_top_m = 0.036
pin_spacing_m = 0.012
pin_phase_deg = 90
speed_rpm = 300
)";

// The small pin mill with its stirrer written by `stirdem geometry` (64 segments) as the mesh.
std::filesystem::path stl_mill(const std::filesystem::path& dir) {
  const auto r = test::run_stirdem("geometry " + test::example("08_small_pin_mill") +
                                   " --segments 64 --out " + (dir / "geo").string());
  EXPECT_EQ(r.exit_status, 0) << r.output;
  const std::string text =
      test::with(test::read_text(test::example("08_small_pin_mill")), kPins,
                 "[stirrer]\nkind = \"mesh\"\nfile = \"geo/stirrer.stl\"\nspeed_rpm = 300\n");
  std::ofstream(dir / "case.toml") << text;
  return dir / "case.toml";
}

TEST(GeometryCli, WritesTheSurfacesAndTheStirrerAsAClosedStl) {
  const auto dir = test::scratch_dir("geometry");
  const auto r = test::run_stirdem("geometry " + test::example("08_small_pin_mill") +
                                   " --segments 32 --out " + (dir / "geo").string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("pin2"), std::string::npos) << r.output;
  const std::string vtp = test::read_text(dir / "geo" / "surfaces.vtp");
  EXPECT_NE(vtp.find("<VTKFile type=\"PolyData\""), std::string::npos);
  // Shaft and two pins, each a closed cylinder of 32 segments (4 x 32 triangles).
  const SurfaceMesh stl = read_mesh_file((dir / "geo" / "stirrer.stl").string());
  EXPECT_EQ(stl.triangles.size(), 3u * 4u * 32u);
  const ContactMesh mesh(stl);
  EXPECT_TRUE(mesh.topology().closed());
  EXPECT_EQ(mesh.topology().components, 3u);
  EXPECT_GT(mesh.signed_volume_m3(), 0.0);
  // Again into the same directory: refused without --overwrite, one line, exit 2.
  const auto again = test::run_stirdem("geometry " + test::example("08_small_pin_mill") +
                                       " --out " + (dir / "geo").string());
  EXPECT_EQ(again.exit_status, 2) << again.output;
}

TEST(GeometryCli, CheckDescribesAMeshStirrer) {
  const auto dir = test::scratch_dir("mesh_check");
  const auto r = test::run_stirdem("check " + stl_mill(dir).string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(
      r.output.find("# mesh stirrer: 768 triangles from geo/stirrer.stl, closed, normals out"),
      std::string::npos)
      << r.output;
}

TEST(GeometryCli, MalformedStirrerFilesAreRefusedInOneLine) {
  const auto dir = test::scratch_dir("mesh_bad");
  const auto case_path = stl_mill(dir);
  const std::string text = test::read_text(case_path);
  std::string stl = test::read_text(dir / "geo" / "stirrer.stl");
  std::ofstream(dir / "truncated.stl", std::ios::binary) << stl.substr(0, stl.size() - 7);
  test::expect_run_refused(
      "truncated_stl",
      test::with(text, "file = \"geo/stirrer.stl\"",
                 "file = \"" + (dir / "truncated.stl").string() + "\""),
      "truncated.stl: a binary STL whose header counts 768 triangles must be 38484 bytes long");
  test::expect_run_refused("missing_stl",
                           test::with(text, "file = \"geo/stirrer.stl\"", "file = \"nowhere.stl\""),
                           "nowhere.stl: no such mesh file");
  test::expect_run_refused("mesh_without_file",
                           test::with(text, "file = \"geo/stirrer.stl\"\n", ""),
                           "a mesh stirrer needs file");
  test::expect_run_refused("mesh_too_wide",
                           test::with(text, "file = \"geo/stirrer.stl\"",
                                      "file = \"" + (dir / "geo" / "stirrer.stl").string() +
                                          "\"\nrotate_deg = [90, 0, 0]"),
                           "the mesh stirrer");
}

TEST(GeometryCli, MeshStirrerDrawsThePinsPower) {
  // The same mill, charge and seed, once with the analytic pins and once with their
  // 64-segment mesh (facets 0.12 % inside the circles): the powers agree within the runs'
  // statistics, and the mesh run's ledger closes as the analytic one's does.
  const auto dir = test::scratch_dir("mesh_power");
  const auto pins = test::run_stirdem("run " + test::example("08_small_pin_mill") + " --out " +
                                      (dir / "pins").string());
  ASSERT_EQ(pins.exit_status, 0) << pins.output;
  const auto mesh =
      test::run_stirdem("run " + stl_mill(dir).string() + " --out " + (dir / "mesh").string());
  ASSERT_EQ(mesh.exit_status, 0) << mesh.output;
  const auto a = nlohmann::json::parse(test::read_text(dir / "pins" / "summary.json"));
  const auto b = nlohmann::json::parse(test::read_text(dir / "mesh" / "summary.json"));
  const double pa = a["power_mean_W"], pb = b["power_mean_W"];
  const double sa = a["power_sem_W"], sb = b["power_sem_W"];
  std::printf("[measured] small pin mill: pins %.4g +- %.2g W, mesh %.4g +- %.2g W\n", pa, sa, pb,
              sb);
  EXPECT_GT(pb, 0.5 * pa);  // (the mesh's pins take part)
  EXPECT_LT(std::abs(pa - pb), 2.0 * std::hypot(sa, sb));
  EXPECT_LT(std::abs(b["energy_balance_error_rel"].get<double>()), 0.01);
}

}  // namespace
}  // namespace stirdem
