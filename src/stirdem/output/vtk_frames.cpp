// SPDX-License-Identifier: MIT
#include "stirdem/output/vtk_frames.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <stdexcept>

#include "stirdem/output/file_text.hpp"

namespace stirdem {

namespace fs = std::filesystem;

namespace {

static_assert(std::endian::native == std::endian::little, "the frames say LittleEndian");

template <class T>
constexpr const char* vtk_type() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "UInt32";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
}

// A VTK XML file's arrays in binary appended (raw) form: each array's element names its
// offset into the block, where its byte count (UInt64, as header_type says) and its bytes are.
class AppendedArrays {
 public:
  template <class T>
  std::string array(const std::string& name, int components, const T* values, std::size_t count,
                    const std::string& indent) {
    const std::string element = fmt::format(
        "{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        indent, vtk_type<T>(), xml_escaped(name), components, data_.size());
    const std::uint64_t bytes = count * sizeof(T);
    data_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    if (bytes > 0) data_.append(reinterpret_cast<const char*>(values), bytes);
    return element;
  }
  template <class T>
  std::string array(const std::string& name, int components, const std::vector<T>& v,
                    const std::string& indent) {
    return array(name, components, v.data(), v.size(), indent);
  }
  std::string vectors(const std::string& name, const std::vector<Vec3>& v,
                      const std::string& indent) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    return array(name, 3, reinterpret_cast<const double*>(v.data()), 3 * v.size(), indent);
  }
  std::string block() const {
    return "  <AppendedData encoding=\"raw\">\n   _" + data_ + "\n  </AppendedData>\n";
  }

 private:
  std::string data_;
};

// Field data every frame carries: its time (ParaView's TimeValue) and a table of names.
std::string field_data(double time_s, const std::string& names_key,
                       const std::vector<std::string>& names) {
  std::string text = fmt::format(
      "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
      "format=\"ascii\">{}</DataArray>\n",
      time_s);
  // A string array: each name's characters as numbers, each name ended by a 0.
  text += fmt::format(
      "      <Array type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" "
      "format=\"ascii\">",
      names_key, names.size());
  for (const std::string& n : names) {
    for (unsigned char c : n) text += fmt::format("{} ", static_cast<int>(c));
    text += "0 ";
  }
  return text + "</Array>\n    </FieldData>\n";
}

std::string frame_name(const char* what, std::size_t k, const char* ext) {
  return fmt::format("{}_{:06d}.{}", what, k, ext);
}

}  // namespace

void write_surfaces_vtp(const fs::path& path, const SceneSetup& setup,
                        const std::vector<SurfaceMesh>& body_meshes,
                        const std::vector<double>& group_angles_rad, double time_s) {
  std::vector<Vec3> points;
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::int32_t> surface;
  std::vector<std::uint8_t> moving;
  std::vector<std::string> names;
  for (std::size_t s = 0; s < setup.shapes.size(); ++s) {
    const Shape& shape = setup.shapes[s];
    names.push_back(shape.name);
    const ShapeGroup* g =
        shape.group >= 0 ? &setup.groups[static_cast<std::size_t>(shape.group)] : nullptr;
    const SurfaceMesh mesh =
        g != nullptr
            ? turned(body_meshes[s], *g, group_angles_rad.at(static_cast<std::size_t>(shape.group)))
            : body_meshes[s];
    const auto base = static_cast<std::int64_t>(points.size());
    points.insert(points.end(), mesh.points_m.begin(), mesh.points_m.end());
    for (const auto& t : mesh.triangles) {
      for (std::uint32_t k : t) connectivity.push_back(base + k);
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
      surface.push_back(static_cast<std::int32_t>(s));
      moving.push_back(g != nullptr && g->is_moving() ? 1 : 0);
    }
  }
  AppendedArrays a;
  std::string text = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n{}"
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      field_data(time_s, "surface_names", names), points.size(), offsets.size());
  text += "      <CellData Scalars=\"surface\">\n";
  text += a.array("surface", 1, surface, "        ");
  text += a.array("moving", 1, moving, "        ");
  text += "      </CellData>\n      <Points>\n";
  text += a.vectors("Points", points, "        ");
  text += "      </Points>\n      <Polys>\n";
  text += a.array("connectivity", 1, connectivity, "        ");
  text += a.array("offsets", 1, offsets, "        ");
  text += "      </Polys>\n    </Piece>\n  </PolyData>\n";
  text += a.block() + "</VTKFile>\n";
  write_whole_file(path, text);
}

FrameSeries::FrameSeries(fs::path run_dir, const SceneSetup& setup, const Tessellation& t)
    : dir_(std::move(run_dir)) {
  for (const Shape& s : setup.shapes) body_meshes_.push_back(tessellate(s.geometry, t));
}

void FrameSeries::load(ByteReader& in) {
  in.get_vector(times_s_);
}

std::size_t FrameSeries::bytes_per_frame(std::size_t beads, int extra_components) const {
  // Per bead: position, velocity, angular velocity, contact force (3 doubles each), radius,
  // speed, the extra numbers; id and species (4 bytes each); a cell's connectivity, offset
  // (8 bytes each) and type (1).
  const std::size_t per_bead = 8 * (12 + 2 + static_cast<std::size_t>(extra_components)) + 8 + 17;
  std::size_t surfaces = 0;
  for (const SurfaceMesh& m : body_meshes_)
    surfaces += 24 * m.points_m.size() + (24 + 8 + 5) * m.triangles.size();
  return per_bead * beads + surfaces + 4096;
}

void FrameSeries::write(const Simulation& sim, const FrameSpecies& species_of,
                        const std::vector<BeadArray>& extra) {
  const std::size_t k = times_s_.size();
  const fs::path frames = dir_ / "frames";
  fs::create_directories(frames);
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  std::vector<double> speed(n);
  std::vector<Vec3> contact_force(n);
  std::vector<std::int32_t> species(n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  const std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    speed[i] = norm(p.velocity_m_s[i]);
    contact_force[i] = p.force_N[i] - sim.body_force_N(i);
    species[i] = p.id[i] < species_of.of_id.size() ? species_of.of_id[p.id[i]] : -1;
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  AppendedArrays a;
  const std::string in = "        ";
  std::string text = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n{}"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
      "      <PointData Scalars=\"speed_m_s\" Vectors=\"velocity_m_s\">\n",
      field_data(sim.time_s(), "species_names", species_of.names), n, n);
  text += a.array("id", 1, p.id, in);
  text += a.array("species", 1, species, in);
  text += a.array("radius_m", 1, p.radius_m, in);
  text += a.vectors("velocity_m_s", p.velocity_m_s, in);
  text += a.array("speed_m_s", 1, speed, in);
  text += a.vectors("angular_velocity_rad_s", p.angular_velocity_rad_s, in);
  text += a.vectors("contact_force_N", contact_force, in);
  for (const BeadArray& b : extra) {
    if (b.values.size() != n * static_cast<std::size_t>(b.components))
      throw std::logic_error("frame array " + b.name + " does not fit the beads");
    text += a.array(b.name, b.components, b.values, in);
  }
  text += "      </PointData>\n      <Points>\n";
  text += a.vectors("Points", p.position_m, in);
  text += "      </Points>\n      <Cells>\n";
  text += a.array("connectivity", 1, connectivity, in);
  text += a.array("offsets", 1, offsets, in);
  text += a.array("types", 1, types, in);
  text += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  text += a.block() + "</VTKFile>\n";
  write_whole_file(frames / frame_name("beads", k, "vtu"), text);
  write_surfaces_vtp(frames / frame_name("surfaces", k, "vtp"), sim.setup(), body_meshes_,
                     sim.group_angles_rad(), sim.time_s());

  times_s_.push_back(sim.time_s());
  // Both parts in the run directory's frames.pvd (one block each), and each alone in frames/.
  const std::string head =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
      "byte_order=\"LittleEndian\">\n  <Collection>\n";
  const std::string tail = "  </Collection>\n</VTKFile>\n";
  std::string both = head, beads = head, surfaces = head;
  for (std::size_t j = 0; j < times_s_.size(); ++j) {
    const std::string b = frame_name("beads", j, "vtu"), s = frame_name("surfaces", j, "vtp");
    both += fmt::format(
        "    <DataSet timestep=\"{0}\" part=\"0\" name=\"beads\" file=\"frames/{1}\"/>\n"
        "    <DataSet timestep=\"{0}\" part=\"1\" name=\"surfaces\" file=\"frames/{2}\"/>\n",
        times_s_[j], b, s);
    beads += fmt::format("    <DataSet timestep=\"{}\" file=\"{}\"/>\n", times_s_[j], b);
    surfaces += fmt::format("    <DataSet timestep=\"{}\" file=\"{}\"/>\n", times_s_[j], s);
  }
  write_whole_file(frames / "beads.pvd", beads + tail);
  write_whole_file(frames / "surfaces.pvd", surfaces + tail);
  write_whole_file(dir_ / "frames.pvd", both + tail);
}

}  // namespace stirdem
