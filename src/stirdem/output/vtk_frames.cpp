// SPDX-License-Identifier: MIT
#include "stirdem/output/vtk_frames.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace stirdem {

void write_vtk_frame(const std::filesystem::path& path, const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  std::string text = fmt::format(
      "# vtk DataFile Version 3.0\nstirdem particles at t = {} s\nASCII\nDATASET POLYDATA\n"
      "POINTS {} double\n",
      sim.time_s(), n);
  for (const Vec3& x : p.position_m) text += fmt::format("{} {} {}\n", x.x, x.y, x.z);
  text += fmt::format("VERTICES {} {}\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) text += fmt::format("1 {}\n", i);
  text += fmt::format("POINT_DATA {}\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n", n);
  for (double r : p.radius_m) text += fmt::format("{}\n", r);
  text += "SCALARS material int 1\nLOOKUP_TABLE default\n";
  for (int m : p.material) text += fmt::format("{}\n", m);
  text += "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (std::uint32_t id : p.id) text += fmt::format("{}\n", id);
  text += "VECTORS velocity_m_s double\n";
  for (const Vec3& v : p.velocity_m_s) text += fmt::format("{} {} {}\n", v.x, v.y, v.z);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace stirdem
