// SPDX-License-Identifier: MIT
#include "stirdem/engine/chunk_schedule.hpp"

#include <algorithm>

namespace stirdem {

namespace {
// Inside a spin-wait: tells the core it is one.
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

void ChunkSchedule::cut(std::size_t n, int index_bits) {
  particles_ = n;
  const std::size_t chunk_size = std::max(kChunkParticles, (n >> index_bits) + 1);
  const std::size_t chunks = std::max<std::size_t>(1, (n + chunk_size - 1) / chunk_size);
  begin_.resize(chunks + 1);
  for (std::size_t c = 0; c <= chunks; ++c) begin_[c] = n * c / chunks;
}

void ChunkSchedule::balance(int thread_count) {
  const std::size_t chunks = count();
  const auto threads = static_cast<std::size_t>(thread_count);
  // Each chunk's cost: its time in the force pass and the kick since the last balance (when the
  // chunks are the same ones; equal costs before the first measure).
  if (cost_s_.size() != chunks) cost_s_.assign(chunks, 0.0);
  double total = 0.0;
  for (double t : cost_s_) total += t;
  if (total <= 0.0) {
    cost_s_.assign(chunks, 1.0);
    total = static_cast<double>(chunks);
  }
  thread_begin_.assign(threads + 1, chunks);
  thread_begin_[0] = 0;
  double sum = 0.0;
  std::size_t t = 1;
  for (std::size_t c = 0; c < chunks && t < threads; ++c) {
    while (t < threads && sum >= total * static_cast<double>(t) / static_cast<double>(threads))
      thread_begin_[t++] = c;
    sum += cost_s_[c];
  }
  cost_s_.assign(chunks, 0.0);
}

void ChunkSchedule::link(const NeighborLists& lists) {
  const std::size_t chunks = count();
  done_ = std::make_unique<DoneFlag[]>(chunks);
  links_.assign(chunks, Links{});
  for (std::size_t c = 0; c < chunks; ++c) links_[c].first_source = links_[c].last_source = c;
  for (std::size_t a = 0; a < chunks; ++a) {
    std::size_t first_target = a, last_target = a;
    for (std::uint32_t e = lists.pair_offset[begin(a)]; e < lists.pair_offset[end(a)]; ++e) {
      const std::size_t b = chunk_of_particle(lists.pair_partner[e]);
      links_[b].first_source = std::min(links_[b].first_source, a);
      links_[b].last_source = std::max(links_[b].last_source, a);
      first_target = std::min(first_target, b);
      last_target = std::max(last_target, b);
    }
    links_[a].first_target = first_target;
    links_[a].targets = last_target - first_target + 1;
  }
}

void ChunkSchedule::wait_for_sources(std::size_t c, std::uint64_t pass) const {
  for (std::size_t a = links_[c].first_source; a <= links_[c].last_source; ++a)
    while (done_[a].pass.load(std::memory_order_acquire) != pass) spin_pause();
}

}  // namespace stirdem
