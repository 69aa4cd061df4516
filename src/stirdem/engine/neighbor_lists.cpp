// SPDX-License-Identifier: MIT
#include "stirdem/engine/neighbor_lists.hpp"

#include <omp.h>

#include <algorithm>

#include "stirdem/engine/contact_pool.hpp"

namespace stirdem {

namespace {
template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t NeighborLists::open_contacts() const {
  const auto open = [](std::uint32_t slot) { return slot != kNoContact; };
  return static_cast<std::size_t>(std::count_if(pair_slot.begin(), pair_slot.end(), open) +
                                  std::count_if(wall_slot.begin(), wall_slot.end(), open));
}

std::size_t NeighborLists::memory_bytes() const {
  return bytes_of(pair_offset) + bytes_of(pair_partner) + bytes_of(pair_slot) +
         bytes_of(wall_offset) + bytes_of(wall_shape) + bytes_of(wall_facet) + bytes_of(wall_slot) +
         bytes_of(wall_particle);
}

void drop_particle(NeighborLists& lists, std::size_t i) {
  const std::size_t n = lists.pair_offset.size() - 1;
  const auto index = [i](std::uint32_t k) { return k > i ? k - 1 : k; };
  NeighborLists out;
  out.pair_offset.reserve(n);
  out.wall_offset.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == i) continue;
    out.pair_offset.push_back(static_cast<std::uint32_t>(out.pair_partner.size()));
    for (std::uint32_t e = lists.pair_offset[k]; e < lists.pair_offset[k + 1]; ++e) {
      if (lists.pair_partner[e] == i) continue;
      out.pair_partner.push_back(index(lists.pair_partner[e]));
      out.pair_slot.push_back(lists.pair_slot[e]);
    }
    out.wall_offset.push_back(static_cast<std::uint32_t>(out.wall_shape.size()));
    for (std::uint32_t e = lists.wall_offset[k]; e < lists.wall_offset[k + 1]; ++e) {
      out.wall_shape.push_back(lists.wall_shape[e]);
      out.wall_facet.push_back(lists.wall_facet[e]);
      out.wall_particle.push_back(index(lists.wall_particle[e]));
      out.wall_slot.push_back(lists.wall_slot[e]);
    }
  }
  out.pair_offset.push_back(static_cast<std::uint32_t>(out.pair_partner.size()));
  out.wall_offset.push_back(static_cast<std::uint32_t>(out.wall_shape.size()));
  lists = std::move(out);
}

void list_neighbors(NeighborLists& lists, const ParticleStore& p, const CellGrid& grid,
                    std::span<const PlacedShape> shapes, double skin, int thread_count) {
  const std::size_t n = p.size();
  const auto threads = static_cast<std::size_t>(thread_count);
  struct ListPart {
    std::vector<std::uint32_t> partner;
    std::vector<std::uint16_t> shape;
    std::vector<std::uint32_t> facet;
    std::vector<std::uint32_t> shape_particle;
    std::vector<std::uint32_t> near;  // (scratch: a mesh's facets near one particle)
  };
  std::vector<ListPart> parts(threads);
  lists.pair_offset.assign(n + 1, 0);
  lists.wall_offset.assign(n + 1, 0);
#pragma omp parallel num_threads(thread_count)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / threads;
    const std::size_t hi = n * (t + 1) / threads;
    ListPart& part = parts[t];
    for (std::size_t i = lo; i < hi; ++i) {
      // Pairs within R_i + R_j + skin, owned by the particle with the smaller id.
      const Vec3 xi = p.position_m[i];
      const double ri = p.radius_m[i];
      const std::uint32_t idi = p.id[i];
      grid.for_each_neighbor_cell(grid.coords_of(xi), [&](std::size_t c) {
        for (std::uint32_t j = grid.start(c); j < grid.start(c + 1); ++j) {
          if (p.id[j] <= idi) continue;
          const double reach = ri + p.radius_m[j] + skin;
          if (norm2(xi - p.position_m[j]) < reach * reach) part.partner.push_back(j);
        }
      });
      lists.pair_offset[i + 1] = static_cast<std::uint32_t>(part.partner.size());
      // Shape candidates: shapes within R_i + skin, turning shapes at their angle now.
      const auto add = [&](std::size_t s, std::uint32_t facet) {
        part.shape.push_back(static_cast<std::uint16_t>(s));
        part.facet.push_back(facet);
        part.shape_particle.push_back(static_cast<std::uint32_t>(i));
      };
      for (std::size_t s = 0; s < shapes.size(); ++s) {
        if (const ContactMesh* mesh = shapes[s].mesh()) {
          mesh->facets_within(shapes[s].to_body(xi), ri + skin, part.near);
          for (std::uint32_t f : part.near) add(s, f);
        } else if (shapes[s].query(xi).distance_m < ri + skin) {
          add(s, 0);
        }
      }
      lists.wall_offset[i + 1] = static_cast<std::uint32_t>(part.shape.size());
    }
#pragma omp barrier
#pragma omp single
    {
      std::size_t pairs = 0, walls = 0;
      for (const ListPart& q : parts) {
        pairs += q.partner.size();
        walls += q.shape.size();
      }
      lists.pair_partner.resize(pairs);
      lists.pair_slot.assign(pairs, kNoContact);
      lists.wall_shape.resize(walls);
      lists.wall_facet.resize(walls);
      lists.wall_particle.resize(walls);
      lists.wall_slot.assign(walls, kNoContact);
    }  // (a barrier)
    std::uint32_t pair_base = 0, wall_base = 0;
    for (std::size_t u = 0; u < t; ++u) {
      pair_base += static_cast<std::uint32_t>(parts[u].partner.size());
      wall_base += static_cast<std::uint32_t>(parts[u].shape.size());
    }
    for (std::size_t i = lo; i < hi; ++i) {
      lists.pair_offset[i + 1] += pair_base;
      lists.wall_offset[i + 1] += wall_base;
    }
    std::copy(part.partner.begin(), part.partner.end(), lists.pair_partner.begin() + pair_base);
    std::copy(part.shape.begin(), part.shape.end(), lists.wall_shape.begin() + wall_base);
    std::copy(part.facet.begin(), part.facet.end(), lists.wall_facet.begin() + wall_base);
    std::copy(part.shape_particle.begin(), part.shape_particle.end(),
              lists.wall_particle.begin() + wall_base);
  }
}

void carry_slots(NeighborLists& lists, const NeighborLists& old, const ParticleStore& p,
                 std::span<const std::uint32_t> old_id,
                 std::span<const std::uint32_t> old_index_of_id, std::vector<char>& carried,
                 int thread_count) {
  const std::size_t n = p.size();
  const auto threads = static_cast<std::size_t>(thread_count);
  carried.assign(old.pair_slot.size(), 0);
#pragma omp parallel num_threads(thread_count)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / threads;
    const std::size_t hi = n * (t + 1) / threads;
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t oi = old_index_of_id[p.id[i]];
      if (oi == UINT32_MAX) continue;
      for (std::uint32_t e = lists.pair_offset[i]; e < lists.pair_offset[i + 1]; ++e) {
        const std::uint32_t partner_id = p.id[lists.pair_partner[e]];
        for (std::uint32_t oe = old.pair_offset[oi]; oe < old.pair_offset[oi + 1]; ++oe) {
          if (old_id[old.pair_partner[oe]] == partner_id) {
            lists.pair_slot[e] = old.pair_slot[oe];
            carried[oe] = 1;
            break;
          }
        }
      }
      if (old.wall_offset.empty()) continue;
      for (std::uint32_t e = lists.wall_offset[i]; e < lists.wall_offset[i + 1]; ++e)
        for (std::uint32_t oe = old.wall_offset[oi]; oe < old.wall_offset[oi + 1]; ++oe)
          if (old.wall_shape[oe] == lists.wall_shape[e] &&
              old.wall_facet[oe] == lists.wall_facet[e]) {
            lists.wall_slot[e] = old.wall_slot[oe];
            break;
          }
    }
  }
}

}  // namespace stirdem
