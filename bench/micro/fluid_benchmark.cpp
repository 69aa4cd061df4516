// SPDX-License-Identifier: MIT
// The solved slurry's pieces on the lab mill's chamber (the 180 mm chamber about its 26 mm shaft,
// the slurry 0.1 m deep), at the grids a case would use: one fluid step (three Runge-Kutta
// stages, each with its pressure solve), the 31.5k beads mapped onto the grid, and the
// pins' cover of the faces. What a coupling interval costs beside the DEM steps it spans.
//
//   build/release/bench/stirdem-bench-fluid
//   build/release/bench/stirdem-bench-fluid --benchmark_format=json

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "stirdem/core/constants.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/bead_field.hpp"
#include "stirdem/fluid/solid_cover.hpp"
#include "stirdem/fluid/turning_cover.hpp"

namespace stirdem {
namespace {

AnnulusGridSpec lab_chamber(int nr, int ntheta, int nz) {
  return {0.013, 0.090, 0.100, nr, ntheta, nz};
}

// The lab's slurry (examples/10), the shaft at 404 rpm, stirred for a while from rest.
void BM_FluidStep(benchmark::State& state) {
  const AnnulusGrid grid(lab_chamber(static_cast<int>(state.range(0)),
                                     static_cast<int>(state.range(1)),
                                     static_cast<int>(state.range(2))));
  AnnulusFlow flow(grid, {1453.0, 2.48e-3, EndWall::no_slip, EndWall::free_slip});
  flow.set_inner_speed(404.0 * 2.0 * pi / 60.0);
  const double dt = 0.5 * flow.stable_time_step_s();
  for (int k = 0; k < 20; ++k) flow.step(dt);
  for (auto _ : state) flow.step(dt);
  state.counters["cells"] = static_cast<double>(grid.cell_count());
  state.counters["dt_s"] = dt;
}
BENCHMARK(BM_FluidStep)->Args({8, 32, 16})->Args({12, 48, 24})->Unit(benchmark::kMillisecond);

// A new voidage (a bed's, from 0.4 to 1 across the cells): the pressure operator assembled and
// factored again, what each coupling interval pays for the beads' volume.
void BM_SetVoidage(benchmark::State& state) {
  const AnnulusGrid grid(lab_chamber(static_cast<int>(state.range(0)),
                                     static_cast<int>(state.range(1)),
                                     static_cast<int>(state.range(2))));
  AnnulusFlow flow(grid, {1453.0, 2.48e-3, EndWall::no_slip, EndWall::free_slip});
  std::vector<double> voidage(grid.cell_count());
  int round = 0;
  for (auto _ : state) {
    for (int c = 0; c < grid.cell_count(); ++c) voidage[c] = 0.4 + 0.6 * ((c + round) % 7) / 6.0;
    flow.set_voidage(voidage, 1e-3);
    ++round;
  }
  state.counters["cells"] = static_cast<double>(grid.cell_count());
}
BENCHMARK(BM_SetVoidage)->Args({8, 32, 16})->Args({12, 48, 24})->Unit(benchmark::kMillisecond);

// The real charge's 31.5k beads of 4 mm, at random in the lower 0.1 m of the chamber, mapped
// with a kernel two diameters wide.
void BM_MapBeads(benchmark::State& state) {
  const AnnulusGrid grid(lab_chamber(12, 48, 24));
  BeadField field(grid, 0.008);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x, v;
  std::vector<double> r;
  for (int k = 0; k < 31500; ++k) {
    const double radius = std::sqrt(0.015 * 0.015 + (0.088 * 0.088 - 0.015 * 0.015) * u(rng));
    const double theta = 2.0 * pi * u(rng);
    x.push_back({radius * std::cos(theta), radius * std::sin(theta), 0.002 + 0.096 * u(rng)});
    v.push_back({-std::sin(theta), std::cos(theta), 0.0});
    r.push_back(0.002);
  }
  for (auto _ : state) {
    field.build(x, r, v);
    benchmark::DoNotOptimize(field.solid_volume_m3());
  }
  state.counters["beads"] = 31500;
}
BENCHMARK(BM_MapBeads)->Unit(benchmark::kMillisecond);

// The four pins of the lab's stirrer (17 mm across, 120 mm through the axis) at one angle.
SignedDistance lab_pins() {
  return [](const Vec3& x) {
    const double pin_r = 0.0085;
    double d = 1e9;
    for (int k = 0; k < 4; ++k) {
      const double a = k * pi / 2.0, z = 0.02 + 0.02 * k;
      const Vec3 axis{std::cos(a), std::sin(a), 0.0};
      const Vec3 rel{x.x, x.y, x.z - z};
      const double along = std::clamp(dot(rel, axis), -0.06, 0.06);
      d = std::min(d, norm(rel - axis * along) - pin_r);
    }
    return d;
  };
}

// Sampled afresh.
void BM_PinCover(benchmark::State& state) {
  const AnnulusGrid grid(lab_chamber(12, 48, 24));
  const auto velocity = [](const Vec3& x) { return Vec3{-42.3 * x.y, 42.3 * x.x, 0.0}; };
  for (auto _ : state) benchmark::DoNotOptimize(cover_faces(grid, lab_pins(), velocity));
}
BENCHMARK(BM_PinCover)->Unit(benchmark::kMillisecond);

// The same pins sampled once and turned (TurningCover): what each coupling pays.
void BM_PinCoverTurned(benchmark::State& state) {
  const AnnulusGrid grid(lab_chamber(12, 48, 24));
  const TurningCover turning(grid, lab_pins());
  double angle = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(turning.at(angle, 42.3));
    angle += 0.01;
  }
}
BENCHMARK(BM_PinCoverTurned)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stirdem

BENCHMARK_MAIN();
