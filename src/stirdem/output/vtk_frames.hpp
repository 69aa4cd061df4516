// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/core/byte_stream.hpp"
#include "stirdem/engine/simulation.hpp"
#include "stirdem/geometry/surface_mesh.hpp"

namespace stirdem {

// A per-bead array a frame carries beside the kinematics, by particle index (components
// interleaved), where the run has it (dissipated power, wear rates).
struct BeadArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// Who the beads are in a frame: a species index per particle id, and the species' names.
struct FrameSpecies {
  std::vector<std::string> names;
  std::vector<std::int32_t> of_id;
};

// The frames of a run for ParaView: frame k is frames/beads_<k>.vtu (VTK XML unstructured grid,
// one vertex per bead, binary appended data) and frames/surfaces_<k>.vtp (every shape in
// triangles at its group's angle), and frames.pvd the collection of all of them with their
// simulated times, frames/beads.pvd and frames/surfaces.pvd each part's alone (rewritten whole
// at each frame, so that a run stopped anywhere leaves collections ParaView opens).
class FrameSeries {
 public:
  // The setup's shapes are tessellated once; every frame draws its simulation's at their angles.
  FrameSeries(std::filesystem::path run_dir, const SceneSetup& setup, const Tessellation& t);
  void write(const Simulation& sim, const FrameSpecies& species,
             const std::vector<BeadArray>& extra = {});
  std::size_t frames() const { return times_s_.size(); }
  double last_time_s() const { return times_s_.empty() ? -1.0 : times_s_.back(); }
  // The frames written so far (a checkpoint), and back.
  void save(ByteWriter& out) const { out.put_vector(times_s_); }
  void load(ByteReader& in);

  // The size of a frame of n beads with `extra_components` more numbers each, and of the
  // surfaces (bytes), to warn before a run of many.
  std::size_t bytes_per_frame(std::size_t beads, int extra_components) const;

 private:
  std::filesystem::path dir_;
  std::vector<SurfaceMesh> body_meshes_;  // by shape, in its group's frame at angle zero
  std::vector<double> times_s_;
};

// A simulation's surfaces at its groups' present angles, in one VTK XML polydata file (cell
// data: the shape's index, named in the field data, and whether it moves).
void write_surfaces_vtp(const std::filesystem::path& path, const SceneSetup& setup,
                        const std::vector<SurfaceMesh>& body_meshes,
                        const std::vector<double>& group_angles_rad, double time_s);

}  // namespace stirdem
