// SPDX-License-Identifier: MIT
#pragma once

// A coupling: everything that acts on the beads besides their contacts (gravity, a fluid, and
// later what a process's neighbours send). The engine's fused pass (engine/simulation.cpp) calls
// its hooks at the seams the pass has, and is instantiated for each kind of coupling as for each
// normal law (`with_coupling`, couplings.hpp), so that the pass stays one loop and a dry step
// pays nothing for a fluid. The hooks, in the order a pass calls them:
//
//   reach_m()              how far beyond contact its pair and wall terms reach (the lists'
//                          skin grows by it; 0: none)
//   begin_pass(start)      once per pass, before the threads: its arrays sized, its fields
//                          renewed
//   points_due(), make_points(p, lo, hi, dt)
//                          the particles as its pair terms read them, made at the pass's start
//                          when the last kick did not (the pass waits for every thread's)
//   set_body_forces(p, lo, hi, force, torque)
//                          a chunk's body forces, where the last kick did not set them
//   pair_points(), pair_reach_m(), pair_terms(pairs, lo, hi, dt, terms, spill)
//                          the pairs apart by less than its reach, gathered with the contacts
//                          (engine/contact_pass.hpp), and their forces (spill: onto a partner
//                          of another chunk); none where pair_points() is null
//   wall_term(p, i, s, q, group, group_index, dt, terms)
//                          a particle apart from a shape by less than its reach
//   kick(chunk, lo, hi, dt, drift_next, half_skin2, arrays, sums)
//                          the closing half kick of a chunk with its energies, and the next
//                          step's half kick and drift, its body forces set for it
//   end_pass(drift_next)   once per pass, after the threads
//   merge(ledger)          the energies that belong to this step but were made in the last
//   begin_opening(), opening(sums, p, i, drifted, dt), end_opening(thread, sums),
//   finish_opening()       the energies of the half kick and drift of a step that no pass made
//                          (the first, or one after particles came or went), by thread
//   remove(i)              particle i taken out of the run (its arrays follow the store's)
//   reorder(order)         the particles sorted anew (new index k holds old index order[k]),
//                          as the lists' rebuild sorts them: its arrays by particle follow
//   body_force_N(p, i, dt) the body force on a particle, for the analyzers
//   save(out), load(in, ...) its state in a checkpoint, in a section of its own
//   memory_bytes()         what its arrays hold
//
// Its energy goes into the ledger's channels (contact/energy_channels.hpp) that it names in
// `kChannels`, and its potential into the ledger's gravitational store. Its input is checked
// where the case is read (case/slurry_options.cpp for the slurry).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "stirdem/contact/energy_channels.hpp"
#include "stirdem/core/byte_stream.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/dynamics/velocity_verlet.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// A coupling's input that the run shows to be bad: the key of its table that is at fault and
// what is wrong, for the case reader to locate (file:line:col) and throw.
struct CouplingProblem {
  std::string key;
  std::string what;
};

// What a pass tells its coupling when it begins.
struct PassStart {
  const ParticleStore& particles;
  std::span<const ShapeGroup> groups;  // at their speeds of now
  std::uint64_t pass = 0;              // passes so far, this one included
  std::size_t chunks = 0;              // the chunks the particles are cut into
  bool forces_preset = false;          // the last kick set this pass's body forces
};

// A particle as a coupling's pair terms read it (its position, radius and velocity predicted at
// the force's time, v + F dt/2m), in one cache line: a fluid's pairs are several times a bead's
// contacts, and each reads its partner's three from one line instead of three arrays.
struct alignas(64) PairPoint {
  Vec3 position_m;
  double radius_m = 0.0;
  Vec3 velocity_m_s;
};

// Where a coupling's pair and wall terms go in the pass over one chunk: the forces being made
// (by particle), the chunk's energy sums, its forces on each shape and loads on each group.
struct ChunkTerms {
  Vec3* force;
  Vec3* torque;
  EnergyLedger& sums;
  Vec3* shape_force_N;
  GroupLoad* loads;
};

// What the engine needs of a coupling (the hooks above; the comments there say when each is
// called). `Simulation` holds one in an `AnyCoupling` and instantiates its pass for it.
template <class C>
concept Coupling = requires(C& c, const C& cc, const ParticleStore& p, std::size_t i, double dt,
                            ByteWriter& w, ByteReader& r, EnergyLedger& ledger, bool& preset,
                            const KickArrays& a) {
  { C::kName } -> std::convertible_to<std::string_view>;
  { cc.reach_m() } -> std::same_as<double>;
  c.begin_pass(std::declval<const PassStart&>());
  { cc.points_due() } -> std::same_as<bool>;
  c.make_points(p, i, i, dt);
  c.set_body_forces(p, i, i, static_cast<Vec3*>(nullptr), static_cast<Vec3*>(nullptr));
  c.begin_opening();
  c.opening(std::declval<typename C::OpeningSums&>(), p, i, std::declval<const Drifted&>(), dt);
  c.end_opening(i, std::declval<const typename C::OpeningSums&>());
  c.finish_opening();
  { cc.pair_points() } -> std::same_as<const PairPoint*>;
  { cc.pair_reach_m() } -> std::same_as<double>;
  { c.kick(i, i, i, dt, true, dt, a, ledger) } -> std::same_as<KickSums>;
  c.end_pass(true);
  c.merge(ledger);
  c.remove(i);
  c.reorder(std::span<const std::uint32_t>{});
  { cc.body_force_N(p, i, dt) } -> std::same_as<Vec3>;
  cc.save(w);
  c.load(r, p.size(), true, preset);
  { cc.memory_bytes() } -> std::same_as<std::size_t>;
};

// An array by particle put in a new order (new index k holds old index order[k]); an array not
// (yet) of the particles' length is left as it is.
template <class T>
void reorder_by_particle(std::vector<T>& v, std::span<const std::uint32_t> order) {
  if (v.size() != order.size()) return;
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// A coupling's section of a checkpoint: its name, its length, then what `write(out)` puts.
template <class Write>
void save_section(ByteWriter& out, std::string_view name, Write&& write) {
  out.put_string(name);
  const std::size_t at = out.bytes().size();
  out.put(std::uint64_t{0});
  write(out);
  const std::uint64_t length = out.bytes().size() - at - sizeof(std::uint64_t);
  std::memcpy(out.bytes().data() + at, &length, sizeof length);
}
// Reads a section with `read(in)` when it is `name`'s and returns true; skips one of another
// coupling's (a dry state continued wet) and returns false.
template <class Read>
bool load_section(ByteReader& in, std::string_view name, Read&& read) {
  const std::string written = in.get_string();
  const std::uint64_t length = in.length(1);
  const std::size_t start = in.offset();
  if (written != name) {
    in.offset() += length;
    return false;
  }
  read(in);
  if (in.offset() - start != length) in.fail("a coupling section of another length");
  return true;
}

}  // namespace stirdem
