// SPDX-License-Identifier: MIT
#pragma once

#include <omp.h>

#include <cstddef>

namespace stirdem {

// Bins many items into sums on the simulation's threads without a result that depends on
// their number: first each item's bins are worked out in parallel (`place(k)` writes item k's
// slot only), then every thread walks all the items in order and adds only into the bins it
// owns (`add(owns)`, `owns(bin)` true for the thread's bins: blocks of 64 bins in turn, so
// that two threads do not write into the same cache line), so every bin's sum is taken in item
// order whatever the thread count.
template <class Place, class Add>
void place_then_add(int threads, std::size_t items, Place&& place, Add&& add) {
  const auto n = static_cast<std::ptrdiff_t>(items);
#pragma omp parallel num_threads(threads) if (items > 4096)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    const auto count = static_cast<std::size_t>(omp_get_num_threads());
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) place(static_cast<std::size_t>(k));
    add([thread, count](std::size_t bin) { return (bin / 64) % count == thread; });
  }
}

// The same where the sums fall into parts of their own (a field's frames) and adding is the
// costly half: the items are placed in parallel, then each part takes all of them, in order,
// on one thread (`add_part(part)`).
template <class Place, class AddPart>
void place_then_add_by_part(int threads, std::size_t items, std::size_t parts, Place&& place,
                            AddPart&& add_part) {
  const auto n = static_cast<std::ptrdiff_t>(items);
  const auto m = static_cast<std::ptrdiff_t>(parts);
#pragma omp parallel num_threads(threads) if (items > 4096)
  {
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) place(static_cast<std::size_t>(k));
#pragma omp for schedule(static, 1)
    for (std::ptrdiff_t k = 0; k < m; ++k) add_part(static_cast<std::size_t>(k));
  }
}

}  // namespace stirdem
