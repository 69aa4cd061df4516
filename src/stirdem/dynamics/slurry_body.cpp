// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/slurry_body.hpp"

#include <algorithm>
#include <cmath>

namespace stirdem {

VoidageGrid::VoidageGrid(double cell_m, std::function<bool(const Vec3&)> inside)
    : cell_m_(cell_m), inside_(std::move(inside)) {}

long long VoidageGrid::key(long long ix, long long iy, long long iz) const {
  // (Cells within 2^20 of the origin on each axis: far more than any mill holds.)
  constexpr long long kSpan = 1LL << 21;
  return ((ix + kSpan / 2) * kSpan + (iy + kSpan / 2)) * kSpan + (iz + kSpan / 2);
}

double VoidageGrid::fluid_fraction(long long ix, long long iy, long long iz) {
  const long long k = key(ix, iy, iz);
  if (const auto it = fluid_fraction_.find(k); it != fluid_fraction_.end()) return it->second;
  constexpr int kSamples = 4;
  int in = 0;
  for (int a = 0; a < kSamples; ++a)
    for (int b = 0; b < kSamples; ++b)
      for (int c = 0; c < kSamples; ++c) {
        const Vec3 x{(static_cast<double>(ix) + (a + 0.5) / kSamples) * cell_m_,
                     (static_cast<double>(iy) + (b + 0.5) / kSamples) * cell_m_,
                     (static_cast<double>(iz) + (c + 0.5) / kSamples) * cell_m_};
        in += inside_(x) ? 1 : 0;
      }
  // A cell that holds a bead's centre holds some fluid, even where no sample found it.
  const double f = std::max(static_cast<double>(in), 1.0) / (kSamples * kSamples * kSamples);
  fluid_fraction_.emplace(k, f);
  return f;
}

void VoidageGrid::build(std::span<const Vec3> position_m, std::span<const double> radius_m) {
  if (position_m.empty()) return;
  const double inv = 1.0 / cell_m_;
  long long hi[3];
  for (int a = 0; a < 3; ++a) lo_[a] = hi[a] = 0;
  bool first = true;
  auto cell_of = [&](const Vec3& x, long long c[3]) {
    c[0] = static_cast<long long>(std::floor(x.x * inv));
    c[1] = static_cast<long long>(std::floor(x.y * inv));
    c[2] = static_cast<long long>(std::floor(x.z * inv));
  };
  for (const Vec3& x : position_m) {
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))) continue;
    long long c[3];
    cell_of(x, c);
    for (int a = 0; a < 3; ++a) {
      lo_[a] = first ? c[a] : std::min(lo_[a], c[a]);
      hi[a] = first ? c[a] : std::max(hi[a], c[a]);
    }
    first = false;
  }
  for (int a = 0; a < 3; ++a) dims_[a] = hi[a] - lo_[a] + 1;
  voidage_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), 0.0);
  for (std::size_t i = 0; i < position_m.size(); ++i) {
    const Vec3& x = position_m[i];
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))) continue;
    long long c[3];
    cell_of(x, c);
    voidage_[static_cast<std::size_t>(((c[0] - lo_[0]) * dims_[1] + (c[1] - lo_[1])) * dims_[2] +
                                      (c[2] - lo_[2]))] += SlurryBody::volume_m3(radius_m[i]);
  }
  const double cell_volume = cell_m_ * cell_m_ * cell_m_;
  for (long long ix = 0; ix < dims_[0]; ++ix)
    for (long long iy = 0; iy < dims_[1]; ++iy)
      for (long long iz = 0; iz < dims_[2]; ++iz) {
        double& v = voidage_[static_cast<std::size_t>((ix * dims_[1] + iy) * dims_[2] + iz)];
        if (v == 0.0) {
          v = 1.0;
          continue;
        }
        const double fluid = cell_volume * fluid_fraction(ix + lo_[0], iy + lo_[1], iz + lo_[2]);
        v = std::max(1.0 - v / fluid, kLeast);
      }
}

double VoidageGrid::voidage_at(const Vec3& x) const {
  const double inv = 1.0 / cell_m_;
  const long long c[3] = {static_cast<long long>(std::floor(x.x * inv)) - lo_[0],
                          static_cast<long long>(std::floor(x.y * inv)) - lo_[1],
                          static_cast<long long>(std::floor(x.z * inv)) - lo_[2]};
  for (int a = 0; a < 3; ++a)
    if (c[a] < 0 || c[a] >= dims_[a]) return 1.0;
  return voidage_[static_cast<std::size_t>((c[0] * dims_[1] + c[1]) * dims_[2] + c[2])];
}

double SlurryBody::renewed_drag_coefficient(std::size_t i, double radius_m, const FlowAt& at,
                                            const Vec3& x, const Vec3& v) const {
  if (field != nullptr && field[i].wet == 0.0) return 0.0;
  const double eps =
      field != nullptr ? field[i].voidage : (voidage != nullptr ? voidage->voidage_at(x) : 1.0);
  return drag_coefficient_N_s_m(settings->drag, settings->density_kg_m3, settings->viscosity_Pa_s,
                                radius_m, norm(at.velocity_m_s - v), eps);
}

SlurryBody::FlowAt SlurryBody::swirl_at(const Vec3& d, const Vec3& radial, double rho_v) const {
  const FluidFlow& flow = settings->flow;
  // (The table's swirl is in the group's sense at its reference speed: signed, scaled.)
  const double scale = flow_speed_rad_s / std::abs(flow.reference_speed_rad_s);
  const double r = norm(radial);
  if (!(r > 1e-12) || scale == 0.0) return {};
  const SwirlTable::Sample s = flow.swirl->at(r, dot(d, flow.axis));
  const double u = s.u_m_s * scale;
  // The axial vorticity of a swirl is u / r + du/dr (2 Omega for a solid body).
  return {cross(flow.axis, radial) * (u / r), flow.axis * (0.5 * (u / r + s.du_dr_1_s * scale)),
          radial * (-rho_v * u * u / (r * r))};
}

}  // namespace stirdem
