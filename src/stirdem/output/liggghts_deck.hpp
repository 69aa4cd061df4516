// SPDX-License-Identifier: MIT
#pragma once

// A case as an input deck of LIGGGHTS 3.8 (`stirdem export liggghts`): the same particles,
// surfaces, contact laws, time step, gravity and stages, so that a case can be run in both codes
// and their numbers held side by side (docs/validation.md says where the two codes' laws differ).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stirdem/geometry/surface_mesh.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// A mill's stages as the deck runs them: settling with the stirrer at rest until the mean
// kinetic energy per particle is under the threshold (checked every 0.01 s, that is every
// round(0.01 s / time step) steps and at least one, at most settle_max_s), a spin-up and a
// sampling window at the stirrer's speed; the stirrer's power averaged over every step of each
// power interval into power.txt. A deck that continues a run's state (`export --from`: the
// particles as they were, the stirrer turned to where it stood) has no settling: the spin-up
// (none for 0 s) and the sampling from its first step, the mean number of particles each
// particle touches in the thermo output.
struct LiggghtsMillStages {
  int stirrer_group = 0;
  double settle_kinetic_J = 0.0;
  double settle_max_s = 0.0;
  double spin_up_s = 0.0;
  double sampling_s = 0.0;
  double power_interval_s = 0.0;
  std::string continues;         // the state continued (named in the deck); empty: none
  long long sampling_steps = 0;  // the sampling as so many steps (0: sampling_s's)
  bool continued() const { return !continues.empty(); }
};

struct LiggghtsDeckInput {
  std::string source;  // the case file, named in the deck's header
  SceneSetup setup;
  std::vector<ParticleInit> particles;
  SimulationSettings settings;  // time step, gravity, neighbour skin
  ViewBox box;                  // LIGGGHTS's simulation box: every particle and surface inside
  Tessellation tessellation;    // the surfaces that LIGGGHTS has no primitive wall for
  // The angle (rad, about its axis by the right hand) each shape group has turned through at
  // the deck's start, one per group (empty: every group at zero): a moving group's mesh is
  // written turned so (LIGGGHTS's move/mesh turns the mesh from where it was read).
  std::vector<double> group_angles_rad;
  // The linear law's dashpot depends on the pair's effective mass, which LIGGGHTS's
  // hooke/stiffness takes per pair of atom types: each material's particles are binned by mass
  // into at most this many types.
  int size_bins = 8;
  // A scene: run for duration_s, the particles' state into trajectory.txt every
  // dump_interval_s (0: at the end only). A mill: its stages instead.
  double duration_s = 0.0;
  double dump_interval_s = 0.0;
  std::optional<LiggghtsMillStages> mill;
};

struct LiggghtsDeck {
  // File name -> contents: in.liggghts, particles.data, an ASCII STL per meshed surface.
  std::vector<std::pair<std::string, std::string>> files;
  // What differs from stirdem's run of the case (beyond the laws' conventions, which
  // docs/validation.md lists), one line each; also written into the deck's README.
  std::vector<std::string> differences;
  int atom_types = 0;
  // The most any particle's normal dashpot is off its own (the mass bins), relative.
  double damping_binning_error = 0.0;
};

LiggghtsDeck liggghts_deck(const LiggghtsDeckInput& in);

}  // namespace stirdem
