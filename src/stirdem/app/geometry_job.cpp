// SPDX-License-Identifier: MIT
#include "stirdem/app/geometry_job.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/geometry/surface_mesh.hpp"
#include "stirdem/output/mesh_writer.hpp"
#include "stirdem/output/run_directory.hpp"
#include "stirdem/output/vtk_frames.hpp"

namespace stirdem {

std::string describe_meshes(const SceneSetup& setup, double smallest_radius_m) {
  std::string out;
  for (const Shape& s : setup.shapes) {
    const auto* m = std::get_if<MeshShape>(&s.geometry);
    if (m == nullptr) continue;
    const ContactMesh& mesh = *m->mesh;
    const MeshTopology& t = mesh.topology();
    const std::string closed =
        t.closed() && t.flipped_edges == 0
            ? fmt::format("closed, normals {} ({:.4g} cm3 inside)",
                          mesh.signed_volume_m3() > 0 ? "out" : "in",
                          std::abs(mesh.signed_volume_m3()) * 1e6)
            : fmt::format("open ({} open edges, {} of three or more triangles, {} turned edges)",
                          t.boundary_edges, t.non_manifold_edges, t.flipped_edges);
    out += fmt::format(
        "mesh {}: {} triangles from {}, {}, {} part(s); finest edge {:.3g} mm ({:.2g} of the "
        "smallest bead's radius); x {:.4g} to {:.4g}, y {:.4g} to {:.4g}, z {:.4g} to {:.4g} m\n",
        s.name, mesh.facets(), m->source, closed, t.components, mesh.shortest_edge_m() * 1e3,
        mesh.shortest_edge_m() / smallest_radius_m, mesh.lo_m().x, mesh.hi_m().x, mesh.lo_m().y,
        mesh.hi_m().y, mesh.lo_m().z, mesh.hi_m().z);
    if (mesh.shortest_edge_m() < 0.01 * smallest_radius_m)
      out += fmt::format(
          "WARNING: mesh {} has edges under a hundredth of the smallest bead's radius: a bead "
          "sees dozens of its triangles at once, which costs time and says nothing more\n",
          s.name);
  }
  return out;
}

JobReport geometry_job(const GeometryOptions& o) {
  const OverriddenCase given =
      apply_overrides(read_file_text(o.case_path, "case file"), o.case_path, o.sets);
  SceneSetup setup;
  Tessellation t;
  if (is_mill_case(given.text, given.source)) {
    const MillCase c = parse_mill_case(given.text, given.source);
    setup = c.setup;
    t = stirred_mill_tessellation(c.mill);
  } else {
    const SceneCase c = parse_scene_case(given.text, given.source);
    setup = c.setup;
    t.box = scene_box(c);
  }
  t.segments = o.segments;
  const std::filesystem::path dir =
      o.out_dir.empty() ? std::filesystem::path("geometry") : o.out_dir;
  RunDirectory out(dir, o.overwrite);
  std::vector<SurfaceMesh> meshes;
  for (const Shape& s : setup.shapes) meshes.push_back(tessellate(s.geometry, t));
  write_surfaces_vtp(out.staged("surfaces.vtp"), setup, meshes,
                     std::vector<double>(setup.groups.size(), 0.0), 0.0);
  std::string table =
      fmt::format("{:<16} {:>9} {:>12}  {}\n", "surface", "triangles", "area_cm2", "moves with");
  for (std::size_t s = 0; s < setup.shapes.size(); ++s) {
    const Shape& shape = setup.shapes[s];
    table += fmt::format(
        "{:<16} {:>9} {:>12.4g}  {}\n", shape.name, meshes[s].triangles.size(),
        meshes[s].area_m2() * 1e4,
        shape.group >= 0 ? setup.groups[static_cast<std::size_t>(shape.group)].name : "(static)");
  }
  std::string written = "surfaces.vtp";
  for (std::size_t g = 0; g < setup.groups.size(); ++g) {
    SurfaceMesh joined;
    for (std::size_t s = 0; s < setup.shapes.size(); ++s)
      if (setup.shapes[s].group == static_cast<int>(g)) joined.append(meshes[s]);
    if (joined.triangles.empty()) continue;
    const std::string name = setup.groups[g].name + ".stl";
    write_stl(out.staged(name), joined);
    written += ", " + name;
  }
  out.commit();
  JobReport r;
  r.directory = dir;
  r.table = table + fmt::format("wrote {} into {}/\n", written, dir.string());
  return r;
}

}  // namespace stirdem
