// SPDX-License-Identifier: MIT
#pragma once

// The slurry of a solved flow (flow = "solved"), as a coupling: the fluid between the beads is
// solved on a grid of the chamber (fluid/annulus_flow.hpp, the locally averaged equations,
// model A), driven by the stirrer (the shaft as the grid's turning inner wall, the pins and
// discs through the faces they cover, volume penalisation) and by the beads (their volume in
// the continuity, the reaction of their drag as a source), and the beads feel it through the
// closures of the assumed slurry (assumed_slurry.hpp): Di Felice's drag at the fluid's velocity
// and voidage where each bead is, the pressure gradient's push, the rotational drag, buoyancy,
// and the films or the wet restitution as sub-grid closures.
//
// The coupling: every `coupling_interval_s` (coupling_steps of the case's DEM step; whole steps
// of the step being taken), in this order:
//   1. the beads in the slurry (below its level) mapped onto the grid (fluid/bead_field.hpp):
//      the voidage per cell, and each face's drag rate K = sum beta / (rho_f eps V) towards the
//      beads' beta-weighted mean velocity;
//   2. the fluid stepped over the next interval (in stable steps), the stirrer's cover turned
//      to its angle (fluid/turning_cover.hpp), the drag implicit at those rates, and explicit
//      the reaction of the drag impulses the beads took in the last interval less what the
//      last step's implicit drag gave the fluid;
//   3. the fluid's velocity, pressure gradient, rotation and voidage sampled at each bead, for
//      the drag and push of the next interval's DEM steps.
// Each bead's impulse is summed in cylindrical components (radial, about the axis, axial) and
// spread with the weights its samples are read with, so that over a run the fluid gets exactly
// the reaction of the beads' drag (z, about the axis and radially, to round-off; the last
// step's implicit part ahead of the beads), and the stiff part of the exchange, a dense bed's
// drag on the fluid, is implicit. `check` refuses an interval over which the drag would relax
// the fluid more than twice (the beads' samples would lag it) or the stirrer's tip would move
// more than the kernel's half-width.
//
// The energies: the stirrer's work on the fluid (the shaft's viscous torque, the pins' push)
// is channel fluid_stirring; the fluid's viscous dissipation and that at the covered faces
// (the unresolved boundary layer around the pins) fluid_viscous; its kinetic energy the store
// fluid_kinetic. The fluid's work on the beads is counted on the beads' side (fluid_work, by
// the kick, as for an assumed flow) less what the fluid's own balance says it gave, so that
// fluid_work is the exchange's mismatch and the ledger of beads and fluid closes as the beads'
// alone.

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stirdem/coupling/assumed_slurry.hpp"
#include "stirdem/coupling/coupling.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/bead_field.hpp"
#include "stirdem/fluid/turning_cover.hpp"

namespace stirdem {

// The fluid's energies since the start (J) and what the last coupling measured.
struct FluidReport {
  double shaft_work_J = 0.0;         // the shaft's viscous torque x its angle turned
  double cover_work_J = 0.0;         // the pins' and discs' push on the fluid x their velocity
  double viscous_J = 0.0;            // the grid's viscous dissipation
  double cover_dissipation_J = 0.0;  // at the covered faces
  double given_to_beads_J = 0.0;     // what the fluid's own balance says it gave the beads
  double kinetic_J = 0.0;            // now
  double shaft_torque_N_m = 0.0;     // the last coupling's: on the shaft's surface
  double cover_torque_N_m = 0.0;     // ... on the covered parts
  int substeps = 0;                  // fluid steps in the last coupling interval
  std::uint64_t couplings = 0;
};

class SolvedSlurry {
 public:
  static constexpr std::string_view kName = "solved_slurry";
  static constexpr std::array<Channel, 6> kChannels{
      Channel::drag,        Channel::rotational_drag, Channel::fluid_work,
      Channel::lubrication, Channel::fluid_stirring,  Channel::fluid_viscous};

  // `shapes`: the run's shapes, placed at time zero (those of the flow's group that turn are
  // the stirrer's parts the fluid sees besides the shaft).
  SolvedSlurry(const SlurrySettings& settings, const Vec3& gravity_m_s2,
               std::span<const PlacedShape> shapes, int threads, double time_step_s);
  SolvedSlurry(SolvedSlurry&&) noexcept;
  SolvedSlurry& operator=(SolvedSlurry&&) noexcept;
  ~SolvedSlurry();

  // The kernel and the interval against the run's step and beads: a kernel narrower than half
  // a cell, an interval beyond the drag's relaxation (K dt > 1) or in which the stirrer's tip
  // moves farther than the kernel's half-width (the fluid's own stability is kept by stepping
  // it in stable steps within the interval). `min_radius_m`: of the beads; `tip_speed_m_s`:
  // the stirrer's.
  static std::optional<CouplingProblem> check(const SlurrySettings& s, double time_step_s,
                                              double min_radius_m, double tip_speed_m_s);
  // The DEM steps per fluid step a case gets by default: the interval no longer than half the
  // drag's relaxation time (at the densest packing, the smallest bead) and than the time the
  // stirrer's tip takes to cross a quarter of the kernel's half-width (the beads' samples go
  // stale as they move).
  static int default_coupling_steps(const SlurrySettings& s, double time_step_s,
                                    double min_radius_m, double tip_speed_m_s);

  double reach_m() const { return beads_.reach_m(); }
  void begin_pass(const PassStart& start);
  bool points_due() const { return beads_.points_due(); }
  void make_points(const ParticleStore& p, std::size_t lo, std::size_t hi, double dt) {
    beads_.make_points(p, lo, hi, dt);
  }
  void set_body_forces(const ParticleStore& p, std::size_t lo, std::size_t hi, Vec3* force,
                       Vec3* torque) {
    beads_.set_body_forces(p, lo, hi, force, torque);
  }
  const PairPoint* pair_points() const { return beads_.pair_points(); }
  double pair_reach_m() const { return beads_.pair_reach_m(); }
  template <class Spill>
  void pair_terms(std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs, std::size_t lo,
                  std::size_t hi, double dt, ChunkTerms& terms, Spill&& spill) const {
    beads_.pair_terms(pairs, lo, hi, dt, terms, std::forward<Spill>(spill));
  }
  void wall_term(const ParticleStore& p, std::size_t i, std::uint16_t s, const SurfaceQuery& q,
                 const ShapeGroup* group, int group_index, double dt, ChunkTerms& terms) const {
    beads_.wall_term(p, i, s, q, group, group_index, dt, terms);
  }
  KickSums kick(std::size_t chunk, std::size_t lo, std::size_t hi, double dt, bool drift_next,
                double half_skin2, const KickArrays& a, EnergyLedger& sums);
  // (The forces the pass set are the new samples': from now on those close them.)
  void end_pass(bool drift_next) {
    beads_.end_pass(drift_next);
    closing_old_ = false;
    wire();
  }
  void merge(EnergyLedger& ledger);

  using OpeningSums = AssumedSlurry::OpeningSums;
  void begin_opening() { beads_.begin_opening(); }
  void opening(OpeningSums& sums, const ParticleStore& p, std::size_t i, const Drifted& d,
               double dt) const {
    beads_.opening(sums, p, i, d, dt);
  }
  void end_opening(std::size_t thread, const OpeningSums& sums) {
    beads_.end_opening(thread, sums);
  }
  void finish_opening() { beads_.finish_opening(); }

  void remove(std::size_t i);
  void reorder(std::span<const std::uint32_t> order);
  Vec3 body_force_N(const ParticleStore& p, std::size_t i, double dt) const {
    return beads_.body_force_N(p, i, dt);
  }
  void save(ByteWriter& out) const;
  void load(ByteReader& in, std::size_t particles, bool initialized, bool& forces_preset);
  std::size_t memory_bytes() const;

  // The fluid (for the analyzers and writers): its flow, the beads as it sees them, its
  // energies; the height of the grid's z = 0 in the world (the chamber's bottom).
  const AnnulusFlow& flow() const { return *flow_; }
  const BeadField& bead_field() const { return *field_; }
  const FluidReport& report() const { return report_; }
  // The fluid at each bead as the last coupling sampled it (by particle index).
  const std::vector<FlowSample>& samples() const { return samples_[next_]; }
  // The fluid's swirl u_theta at radius r, its mean over theta and over the slurry's height.
  double mean_swirl_m_s(double r_m) const;
  double bottom_z_m() const { return settings_.solved.bottom_z_m; }
  // What went wrong with the fluid at the last coupling, naming the cell (empty: nothing): a
  // velocity that is not finite, or one so fast that the interval needs more than
  // kMostSubsteps of its stable steps (a flow running away).
  static constexpr int kMostSubsteps = 200;
  const std::string& problem() const { return problem_; }

 private:
  void couple(const PassStart& start);
  void sample_beads(const ParticleStore& p);
  std::string describe_fastest(const std::string& what) const;
  void wire();

  SlurrySettings settings_;
  Vec3 gravity_m_s2_;
  AssumedSlurry beads_;
  std::unique_ptr<AnnulusFlow> flow_;
  std::unique_ptr<BeadField> field_;
  std::unique_ptr<TurningCover> cover_;
  // The samples by bead: [next_] sets the next forces; the other set the present ones until the
  // pass after a coupling has closed them.
  std::array<std::vector<FlowSample>, 2> samples_;
  int next_ = 0;
  bool closing_old_ = false;
  std::vector<Vec3> exchange_N_s_;         // each bead's drag impulse since the last coupling
  std::vector<double> implicit_drag_N_s_;  // by face: what the last step's implicit drag gave
  std::uint64_t due_passes_ = 1;           // DEM steps from the last coupling to the next
  std::vector<std::uint32_t> wet_;         // the beads below the level at the last coupling
  std::uint64_t last_coupling_pass_ = 0;
  bool coupled_ = false;
  double since_coupling_s_ = 0.0;  // DEM time since the last coupling
  double angle_rad_ = 0.0;         // the stirrer's turn since time zero
  double stirrer_speed_rad_s_ = 0.0;
  double time_step_s_ = 0.0;  // the DEM's, as the last kick took it
  std::string problem_;
  FluidReport report_;
  FluidReport step_;  // the last coupling's step alone
  double step_kinetic_change_J_ = 0.0;
  // What the ledger holds of the fluid's energies.
  double merged_stirring_J_ = 0.0, merged_viscous_J_ = 0.0, merged_given_J_ = 0.0;
};

}  // namespace stirdem
