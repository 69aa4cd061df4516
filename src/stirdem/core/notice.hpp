// SPDX-License-Identifier: MIT
#pragma once

// A notice: one line for the user about what they gave that is no error (a key's old spelling,
// read as its new one). It goes to stderr, each line once a process (a sweep reads its case
// again for every point), or, while a sink is set (a test), to the sink, every time.

#include <cstdio>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <utility>

namespace stirdem {

using NoticeSink = std::function<void(const std::string& line)>;

namespace detail {
struct NoticeState {
  std::mutex mutex;
  NoticeSink sink;
  std::set<std::string> written;  // (to stderr)
};
inline NoticeState& notice_state() {
  static NoticeState s;
  return s;
}
}  // namespace detail

// Sends the notices to `sink` (empty: to stderr again); returns the sink before.
inline NoticeSink set_notice_sink(NoticeSink sink) {
  detail::NoticeState& s = detail::notice_state();
  const std::lock_guard lock(s.mutex);
  std::swap(s.sink, sink);
  return sink;
}

inline void notice(const std::string& line) {
  detail::NoticeState& s = detail::notice_state();
  const std::lock_guard lock(s.mutex);
  if (s.sink)
    s.sink(line);
  else if (s.written.insert(line).second)
    std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace stirdem
