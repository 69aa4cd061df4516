// SPDX-License-Identifier: MIT
#include "stirdem/output/field_files.hpp"

#include <fmt/format.h>

#include <cctype>
#include <fstream>
#include <stdexcept>

#include "stirdem/core/constants.hpp"
#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/figures.hpp"

namespace stirdem {

namespace fs = std::filesystem;

namespace {

std::ofstream open_for_writing(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

void close_checked(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// One VTK XML DataArray of doubles, ASCII, shortest round-trip text.
void data_array(std::ofstream& out, const std::string& name, const std::vector<double>& v,
                int components = 1) {
  out << fmt::format(
      "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" "
      "format=\"ascii\">\n          ",
      name, components);
  for (std::size_t k = 0; k < v.size(); ++k) out << (k == 0 ? "" : " ") << fmt::format("{}", v[k]);
  out << "\n        </DataArray>\n";
}

std::vector<double> edges(std::size_t n, auto&& edge) {
  std::vector<double> e(n + 1);
  for (std::size_t k = 0; k <= n; ++k) e[k] = edge(k);
  return e;
}

void write_vtr(const fs::path& path, const FieldRecorder& r, const FieldFrame& f,
               const std::vector<FieldQuantity>& q) {
  const CylindricalGrid& g = f.grid;
  std::ofstream out = open_for_writing(path);
  const std::string extent =
      fmt::format("0 {} 0 {} 0 {}", g.r_cells(), g.theta_cells(), g.z_cells());
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <RectilinearGrid WholeExtent=\"" << extent << "\">\n"
      << "    <FieldData>\n";
  data_array(out, "window_s", {r.window_s()});
  out << "    </FieldData>\n"
      << "    <Piece Extent=\"" << extent << "\">\n"
      << "      <CellData>\n";
  for (const FieldQuantity& fq : q) data_array(out, fq.name, fq.values);
  out << "      </CellData>\n"
      << "      <Coordinates>\n";
  data_array(out, "r_m", edges(g.r_cells(), [&](std::size_t k) { return g.r_edge_m(k); }));
  data_array(out, "theta_rad",
             edges(g.theta_cells(), [&](std::size_t k) { return g.theta_edge_rad(k); }));
  data_array(out, "z_m", edges(g.z_cells(), [&](std::size_t k) { return g.z_edge_m(k); }));
  out << "      </Coordinates>\n"
      << "    </Piece>\n"
      << "  </RectilinearGrid>\n"
      << "</VTKFile>\n";
  close_checked(out, path);
}

}  // namespace

void write_fluid_field(const fs::path& path, const SolvedSlurry& fluid, double omega_rad_s) {
  const AnnulusFlow& flow = fluid.flow();
  const AnnulusGrid& g = flow.grid();
  const std::vector<double>& u = flow.velocity_m_s();
  const auto n = static_cast<std::size_t>(g.cell_count());
  std::vector<double> ur(n), ut(n), uz(n), swirl(n), pressure(flow.pressure_Pa()),
      voidage(flow.cell_voidage());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ntheta(); ++j)
      for (int i = 0; i < g.nr(); ++i) {
        // (The flat numbering of cells: i fastest, then theta, then z, as the frames' cells.)
        const auto c = static_cast<std::size_t>(g.cell(i, j, k));
        ur[c] = 0.5 * (u[g.r_face(i, j, k)] + u[g.r_face(i + 1, j, k)]);
        ut[c] = 0.5 * (u[g.theta_face(i, j, k)] + u[g.theta_face(i, j + 1, k)]);
        uz[c] = 0.5 * (u[g.z_face(i, j, k)] + u[g.z_face(i, j, k + 1)]);
        swirl[c] = omega_rad_s != 0.0 ? ut[c] / (omega_rad_s * g.r_centre_m(i)) : 0.0;
      }
  std::ofstream out = open_for_writing(path);
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", g.nr(), g.ntheta(), g.nz());
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <RectilinearGrid WholeExtent=\"" << extent << "\">\n"
      << "    <Piece Extent=\"" << extent << "\">\n"
      << "      <CellData>\n";
  data_array(out, "u_r_m_s", ur);
  data_array(out, "u_theta_m_s", ut);
  data_array(out, "u_z_m_s", uz);
  data_array(out, "pressure_Pa", pressure);
  data_array(out, "voidage", voidage);
  data_array(out, "u_theta_over_omega_r", swirl);
  out << "      </CellData>\n"
      << "      <Coordinates>\n";
  data_array(out, "r_m", edges(static_cast<std::size_t>(g.nr()), [&](std::size_t k) {
               return g.r_face_m(static_cast<int>(k));
             }));
  data_array(out, "theta_rad", edges(static_cast<std::size_t>(g.ntheta()), [&](std::size_t k) {
               return g.theta_face_rad(static_cast<int>(k));
             }));
  data_array(out, "z_m", edges(static_cast<std::size_t>(g.nz()), [&](std::size_t k) {
               return fluid.bottom_z_m() + g.z_face_m(static_cast<int>(k));
             }));
  out << "      </Coordinates>\n"
      << "    </Piece>\n"
      << "  </RectilinearGrid>\n"
      << "</VTKFile>\n";
  close_checked(out, path);
}

namespace {

void write_field_csv(const fs::path& path, const FieldFrame& f,
                     const std::vector<FieldQuantity>& q) {
  const CylindricalGrid& g = f.grid;
  std::vector<std::string> header{"r_lo_m", "r_hi_m", "theta_lo_rad", "theta_hi_rad",
                                  "z_lo_m", "z_hi_m", "volume_m3"};
  for (const FieldQuantity& fq : q) header.push_back(fq.name);
  CsvWriter csv(path, header);
  for (std::size_t iz = 0; iz < g.z_cells(); ++iz)
    for (std::size_t it = 0; it < g.theta_cells(); ++it)
      for (std::size_t ir = 0; ir < g.r_cells(); ++ir) {
        const std::size_t k = g.index(ir, it, iz);
        csv.add(g.r_edge_m(ir)).add(g.r_edge_m(ir + 1));
        csv.add(g.theta_edge_rad(it)).add(g.theta_edge_rad(it + 1));
        csv.add(g.z_edge_m(iz)).add(g.z_edge_m(iz + 1)).add(g.volume_m3(k));
        for (const FieldQuantity& fq : q) csv.add(fq.values[k]);
        csv.end_row();
      }
}

const FieldQuantity& quantity(const std::vector<FieldQuantity>& q, const std::string& name) {
  for (const FieldQuantity& fq : q)
    if (fq.name == name) return fq;
  throw std::logic_error("no field quantity " + name);
}

// The r-z map of a quantity, its cells averaged around the axis (by volume, which is the same
// for every theta cell of a ring).
FigureMap rz_map(const CylindricalGrid& g, const FieldQuantity& fq, std::string label) {
  FigureMap m;
  m.x_edges = edges(g.r_cells(), [&](std::size_t k) { return 1e3 * g.r_edge_m(k); });
  m.y_edges = edges(g.z_cells(), [&](std::size_t k) { return 1e3 * g.z_edge_m(k); });
  m.values.assign(g.r_cells() * g.z_cells(), 0.0);
  for (std::size_t iz = 0; iz < g.z_cells(); ++iz)
    for (std::size_t ir = 0; ir < g.r_cells(); ++ir) {
      double sum = 0.0;
      for (std::size_t it = 0; it < g.theta_cells(); ++it) sum += fq.values[g.index(ir, it, iz)];
      m.values[iz * g.r_cells() + ir] = sum / static_cast<double>(g.theta_cells());
    }
  m.colour_label = std::move(label);
  m.equal_aspect = true;
  return m;
}

}  // namespace

std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-') ? c : '_';
  return s.empty() ? "surface" : s;
}

void write_fields(const fs::path& dir, const FieldRecorder& r) {
  fs::create_directories(dir);
  for (const FieldFrame& f : r.frames()) {
    const std::vector<FieldQuantity> q = field_quantities(r, f);
    write_vtr(dir / (std::string(f.name) + ".vtr"), r, f, q);
    write_field_csv(dir / (std::string(f.name) + ".csv"), f, q);
  }
}

void draw_field_maps(const fs::path& dir, const FieldRecorder& r) {
  for (const FieldFrame& f : r.frames()) {
    if (f.group >= 0) continue;  // the r-z plane is the lab frame's
    const std::vector<FieldQuantity> q = field_quantities(r, f);
    Figure fig{fmt::format("Where the energy goes ({} frame, {:.3g} s)", f.name, r.window_s()), {}};
    for (const auto& [name, label] : {std::pair{"dissipation_W_m3", "dissipation (W/m3)"},
                                      std::pair{"shear_W_m3", "shear dissipation (W/m3)"},
                                      std::pair{"solid_fraction", "solid fraction"}}) {
      FigurePanel p{"r (mm)", "z (mm)", false, {}};
      p.map = rz_map(f.grid, quantity(q, name), label);
      fig.panels.push_back(std::move(p));
    }
    draw_figure(fig, dir / (std::string(f.name) + "_rz"));
  }
}

void write_bead_wear(const fs::path& dir, const WearRecorder& r, const ParticleStore& particles,
                     const std::vector<Species>& species, const std::vector<Material>& materials) {
  fs::create_directories(dir);
  const std::vector<BeadIdentity> beads = bead_identities(particles, species);
  const std::vector<std::string> rates{"normal_W",
                                       "shear_W",
                                       "rolling_W",
                                       "archard_W",
                                       "impact_normal_W",
                                       "impact_shear_W",
                                       "impact_shear_above_threshold_W",
                                       "impacts_1_s"};
  auto add_rates = [](CsvWriter& csv, const WearRates& w) {
    csv.add(w.normal_W).add(w.shear_W).add(w.rolling_W).add(w.archard_W);
    csv.add(w.impact_normal_W).add(w.impact_shear_W).add(w.impact_shear_above_W);
    csv.add(w.impacts_1_s);
  };
  {
    std::vector<std::string> header{"id", "species", "size_class", "diameter_m", "mass_kg"};
    header.insert(header.end(), rates.begin(), rates.end());
    header.push_back("archard_volume_m3_s");
    CsvWriter csv(dir / "beads.csv", header);
    for (std::size_t id = 0; id < beads.size(); ++id) {
      const BeadIdentity& b = beads[id];
      const Species& sp = species[b.species];
      const WearRates w = WearRates::of(r.beads()[id], r.window_s());
      csv.add(static_cast<long long>(id)).add(sp.name).add(sp.sizes.class_name(b.size_class));
      csv.add(b.diameter_m).add(b.mass_kg);
      add_rates(csv, w);
      const Material& m = materials[static_cast<std::size_t>(b.material)];
      if (m.hardness_Pa > 0.0 && m.archard_coefficient > 0.0)
        csv.add(m.archard_coefficient / m.hardness_Pa * w.archard_W);  // Archard, V = K F s / H
      else
        csv.add(std::string());
      csv.end_row();
    }
  }
  std::vector<std::string> header{"species", "size_class", "beads", "mass_kg", "mean_diameter_m"};
  for (const std::string& name : rates) header.push_back(name);
  for (const std::string& name : rates) header.push_back(name + "_per_bead");
  CsvWriter csv(dir / "classes.csv", header);
  for (const BeadClass& c : bead_classes(r, beads, species)) {
    csv.add(species[c.species].name).add(species[c.species].sizes.class_name(c.size_class));
    csv.add(static_cast<long long>(c.beads)).add(c.mass_kg).add(c.mean_diameter_m);
    add_rates(csv, c.total);
    add_rates(csv, c.beads > 0 ? c.total / static_cast<double>(c.beads) : WearRates{});
    csv.end_row();
  }
}

void write_surface_maps(const fs::path& dir, const WearRecorder& r,
                        const std::vector<Material>& materials) {
  fs::create_directories(dir);
  for (const SurfaceMap& m : r.maps()) {
    const std::vector<FieldQuantity> q =
        surface_quantities(r, m, materials[static_cast<std::size_t>(m.material())]);
    const std::string stem = file_stem(m.name());
    {
      std::vector<std::string> header{"u_lo", "u_hi", "v_lo_rad", "v_hi_rad", "part", "area_m2"};
      for (const FieldQuantity& fq : q) header.push_back(fq.name);
      CsvWriter csv(dir / (stem + ".csv"), header);
      for (std::size_t k = 0; k < m.size(); ++k) {
        csv.add(m.u_lo(k)).add(m.u_hi(k)).add(m.v_lo(k)).add(m.v_hi(k)).add(m.part(k));
        csv.add(m.area_m2(k));
        for (const FieldQuantity& fq : q) csv.add(fq.values[k]);
        csv.end_row();
      }
    }
    const fs::path path = dir / (stem + ".vtp");
    std::ofstream out = open_for_writing(path);
    std::vector<double> points;
    std::vector<std::size_t> connectivity, offsets;
    for (std::size_t k = 0; k < m.size(); ++k) {
      for (const Vec3& c : m.corners_m(k)) {
        connectivity.push_back(points.size() / 3);
        points.insert(points.end(), {c.x, c.y, c.z});
      }
      offsets.push_back(connectivity.size());
    }
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        << "  <PolyData>\n"
        << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n",
                       points.size() / 3, m.size())
        << "      <Points>\n";
    data_array(out, "position_m", points, 3);
    out << "      </Points>\n"
        << "      <Polys>\n"
        << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n         ";
    for (std::size_t c : connectivity) out << ' ' << c;
    out << "\n        </DataArray>\n"
        << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
    for (std::size_t o : offsets) out << ' ' << o;
    out << "\n        </DataArray>\n"
        << "      </Polys>\n"
        << "      <CellData>\n";
    for (const FieldQuantity& fq : q) data_array(out, fq.name, fq.values);
    out << "      </CellData>\n"
        << "    </Piece>\n"
        << "  </PolyData>\n"
        << "</VTKFile>\n";
    close_checked(out, path);
  }
}

void draw_surface_maps(const fs::path& dir, const WearRecorder& r) {
  for (const SurfaceMap& m : r.maps()) {
    const std::vector<FieldQuantity> q = surface_quantities(r, m, Material{});
    const FieldQuantity& shear = quantity(q, "shear_W_m2");
    FigureMap map;
    map.x_edges = edges(m.v_cells(), [&](std::size_t k) {
      return 180.0 / pi * (k < m.v_cells() ? m.v_lo(k) : m.v_hi(k - 1));
    });
    // Rows by their index (a flat-ended cylinder's faces are rows of no length).
    map.y_edges = edges(m.u_cells(), [](std::size_t k) { return static_cast<double>(k); });
    map.values = shear.values;
    map.colour_label = "shear power (W/m2)";
    const char* along = m.layout() == SurfaceMap::Layout::polar  ? "ring (r from the axis)"
                        : m.layout() == SurfaceMap::Layout::wall ? "row (z from the floor)"
                                                                 : "row (along its axis)";
    const char* around =
        m.from_leading_face() ? "phi (deg, 0 = leading face, 90 = top)" : "theta (deg)";
    FigurePanel p{around, along, false, {}};
    p.map = std::move(map);
    draw_figure({fmt::format("{}: shear power, {:.3g} s", m.name(), r.window_s()), {p}},
                dir / file_stem(m.name()));
  }
}

}  // namespace stirdem
