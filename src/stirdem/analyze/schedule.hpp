// SPDX-License-Identifier: MIT
#pragma once

namespace stirdem {

// Fires every `interval_s` of simulated time (at the first step at or past each multiple).
class Schedule {
 public:
  explicit Schedule(double interval_s) : interval_s_(interval_s) {}
  bool due(double time_s) {
    if (time_s + 1e-12 * interval_s_ < next_s_) return false;
    while (next_s_ <= time_s + 1e-12 * interval_s_) next_s_ += interval_s_;
    return true;
  }
  // When it fires next (a checkpoint keeps it).
  double next_s() const { return next_s_; }
  void set_next_s(double t) { next_s_ = t; }

 private:
  double interval_s_;
  double next_s_ = 0.0;
};

}  // namespace stirdem
