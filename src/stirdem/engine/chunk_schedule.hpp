// SPDX-License-Identifier: MIT
#pragma once

// How the particles' work is shared between threads. The particles (in cell order) are cut
// into chunks of consecutive indices, fixed at each rebuild by the particle count alone; each
// thread works on a contiguous range of chunks in every pass of a step, so that its particles
// stay in its cache, balanced by the time each chunk took (forces and kick) since the last
// balance. There is no barrier between the force pass and the kick: each chunk knows, from the
// rebuild, the chunks whose pairs reach into it (they read its particles' velocities and old
// forces and spill onto them), and is kicked once they have flagged their forces done. Since no
// result depends on which thread computes a chunk, balancing by the clock keeps runs bitwise
// reproducible (docs/performance.md has the measurements behind this).

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "stirdem/engine/neighbor_lists.hpp"

namespace stirdem {

class ChunkSchedule {
 public:
  static constexpr std::size_t kChunkParticles = 512;
  static constexpr std::uint64_t kBalanceSteps = 32;

  // Cuts n particles into chunks of at least kChunkParticles, few enough that a chunk's pool
  // index fits in `index_bits` (the slot's index part).
  void cut(std::size_t n, int index_bits);
  std::size_t count() const { return begin_.size() - 1; }
  std::size_t begin(std::size_t c) const { return begin_[c]; }
  std::size_t end(std::size_t c) const { return begin_[c + 1]; }
  // (begin(c) = n c / count, so this is its inverse.)
  std::size_t chunk_of_particle(std::size_t i) const {
    return ((i + 1) * count() - 1) / particles_;
  }

  // Thread t's chunks, [thread_begin(t), thread_end(t)).
  std::size_t thread_begin(std::size_t t) const { return thread_begin_[t]; }
  std::size_t thread_end(std::size_t t) const { return thread_begin_[t + 1]; }
  // The ranges, by the time each chunk took since the last balance (equal before any).
  void balance(int threads);
  void add_cost(std::size_t c, double seconds) { cost_s_[c] += seconds; }

  // Which chunks' pairs reach into which, from the pair list: chunk c is read and spilled onto
  // by [first_source, last_source] (itself included), and spills onto [first_target,
  // first_target + targets).
  struct Links {
    std::size_t first_source = 0;
    std::size_t last_source = 0;
    std::size_t first_target = 0;
    std::size_t targets = 1;
  };
  void link(const NeighborLists& lists);
  const Links& links(std::size_t c) const { return links_[c]; }

  // The pass whose forces chunk c has finished (release), and the wait for a chunk's sources
  // (acquire).
  void mark_done(std::size_t c, std::uint64_t pass) {
    done_[c].pass.store(pass, std::memory_order_release);
  }
  void wait_for_sources(std::size_t c, std::uint64_t pass) const;

 private:
  std::size_t particles_ = 0;
  std::vector<std::size_t> begin_{0, 0};
  std::vector<std::size_t> thread_begin_;
  std::vector<double> cost_s_;
  std::vector<Links> links_;
  struct alignas(64) DoneFlag {
    std::atomic<std::uint64_t> pass{0};
  };
  std::unique_ptr<DoneFlag[]> done_;
};

}  // namespace stirdem
