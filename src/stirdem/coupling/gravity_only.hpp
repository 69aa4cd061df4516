// SPDX-License-Identifier: MIT
#pragma once

// The dry run's coupling: gravity alone, set into each particle's forces before its contacts
// add theirs; nothing between particles apart, no state of its own.

#include <array>

#include "stirdem/coupling/coupling.hpp"
#include "stirdem/dynamics/body_forces.hpp"

namespace stirdem {

class GravityOnly {
 public:
  static constexpr std::string_view kName = "gravity";
  static constexpr std::array<Channel, 0> kChannels{};

  explicit GravityOnly(const Vec3& gravity_m_s2 = Gravity{}.acceleration_m_s2) {
    gravity_.acceleration_m_s2 = gravity_m_s2;
  }

  double reach_m() const { return 0.0; }
  void begin_pass(const PassStart&) {}
  bool points_due() const { return false; }
  void make_points(const ParticleStore&, std::size_t, std::size_t, double) {}
  void set_body_forces(const ParticleStore& p, std::size_t lo, std::size_t hi, Vec3* force,
                       Vec3* torque) const {
    for (std::size_t i = lo; i < hi; ++i) {
      force[i] = gravity_.force_N(p.mass_kg[i]);
      torque[i] = Vec3{};
    }
  }
  const PairPoint* pair_points() const { return nullptr; }
  double pair_reach_m() const { return 0.0; }
  template <class Spill>
  void pair_terms(std::span<const std::pair<std::uint32_t, std::uint32_t>>, std::size_t,
                  std::size_t, double, ChunkTerms&, Spill&&) const {}
  void wall_term(const ParticleStore&, std::size_t, std::uint16_t, const SurfaceQuery&,
                 const ShapeGroup*, int, double, ChunkTerms&) const {}
  KickSums kick(std::size_t, std::size_t lo, std::size_t hi, double dt, bool drift_next,
                double half_skin2, const KickArrays& a, EnergyLedger&) const {
    return kick_particles(lo, hi, dt, drift_next, gravity_, half_skin2, a);
  }
  void end_pass(bool) {}
  void merge(EnergyLedger&) {}

  // The opening half kick (nothing of its own to add).
  struct OpeningSums {};
  void begin_opening() {}
  void opening(OpeningSums&, const ParticleStore&, std::size_t, const Drifted&, double) const {}
  void end_opening(std::size_t, const OpeningSums&) {}
  void finish_opening() {}

  void remove(std::size_t) {}
  void reorder(std::span<const std::uint32_t>) {}
  Vec3 body_force_N(const ParticleStore& p, std::size_t i, double) const {
    return gravity_.force_N(p.mass_kg[i]);
  }
  void save(ByteWriter& out) const {
    save_section(out, kName, [](ByteWriter&) {});
  }
  // A section of another coupling's: the forces the last kick set are not gravity's.
  void load(ByteReader& in, std::size_t, bool, bool& forces_preset) {
    if (!load_section(in, kName, [](ByteReader&) {})) forces_preset = false;
  }
  std::size_t memory_bytes() const { return 0; }

 private:
  Gravity gravity_;
};

}  // namespace stirdem
