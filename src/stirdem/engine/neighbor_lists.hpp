// SPDX-License-Identifier: MIT
#pragma once

// The Verlet lists of a run: pairs within R_i + R_j + skin and, for each particle, the shapes
// within R_i + skin (of a meshed shape, each of its facets within reach: an entry per facet),
// each entry with the slot of its contact state (kNoContact while apart).

#include <cstdint>
#include <span>
#include <vector>

#include "stirdem/cells/cell_grid.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/particle_store.hpp"

namespace stirdem {

struct NeighborLists {
  // Half pair list: entries [pair_offset[i], pair_offset[i+1]) of particle i hold partners j
  // with id[j] > id[i], and the slot of their contact state.
  std::vector<std::uint32_t> pair_offset;
  std::vector<std::uint32_t> pair_partner;
  std::vector<std::uint32_t> pair_slot;
  // Wall candidates: the shapes near each particle (ascending, a mesh's facets ascending), its
  // index per entry, and the slots.
  std::vector<std::uint32_t> wall_offset;
  std::vector<std::uint16_t> wall_shape;
  std::vector<std::uint32_t> wall_facet;  // a mesh's facet; 0 for an analytic shape
  std::vector<std::uint32_t> wall_particle;
  std::vector<std::uint32_t> wall_slot;

  // The lists' fields, in the order a checkpoint holds them (core/byte_stream.hpp: FieldPut).
  template <class Self, class F>
  static void fields(Self& l, F&& f) {
    f(l.pair_offset);
    f(l.pair_partner);
    f(l.pair_slot);
    f(l.wall_offset);
    f(l.wall_shape);
    f(l.wall_facet);
    f(l.wall_particle);
    f(l.wall_slot);
  }

  bool empty() const { return pair_offset.empty(); }
  std::size_t open_contacts() const;
  std::size_t memory_bytes() const;
};

// The lists without particle i (taken out of the store: the ones after it move down by one):
// its entries and those with it as partner go, every other entry keeps its slot. Its own
// contacts must be closed first (their slots kNoContact).
void drop_particle(NeighborLists& lists, std::size_t i);

// Lists the pairs and shape candidates of the particles (sorted by cell: `grid` built on their
// positions), every slot kNoContact. In parallel: each thread lists a contiguous range of
// particles into buffers of its own, joined in order, so that the lists are entry for entry
// those of one thread.
void list_neighbors(NeighborLists& lists, const ParticleStore& p, const CellGrid& grid,
                    std::span<const PlacedShape> shapes, double skin_m, int threads);

// Gives each entry of `lists` the slot its contact had in `old` (same owner id, same partner id
// or shape and facet); `carried[oe]` marks the old pair entries that were carried.
// `old_index_of_id` maps a stable id to its index in the old order.
void carry_slots(NeighborLists& lists, const NeighborLists& old, const ParticleStore& p,
                 std::span<const std::uint32_t> old_id,
                 std::span<const std::uint32_t> old_index_of_id, std::vector<char>& carried,
                 int threads);

}  // namespace stirdem
