// SPDX-License-Identifier: MIT
#include "stirdem/particles/particle_store.hpp"

#include "stirdem/core/constants.hpp"

namespace stirdem {

std::uint32_t ParticleStore::add(const ParticleInit& init, double density_kg_m3) {
  const double r = init.radius_m;
  const double mass = density_kg_m3 * 4.0 / 3.0 * pi * r * r * r;
  const double inertia = 0.4 * mass * r * r;  // solid sphere
  position_m.push_back(init.position_m);
  velocity_m_s.push_back(init.velocity_m_s);
  angular_velocity_rad_s.push_back(init.angular_velocity_rad_s);
  force_N.push_back({});
  torque_N_m.push_back({});
  radius_m.push_back(r);
  mass_kg.push_back(mass);
  inv_mass_1_kg.push_back(1.0 / mass);
  inertia_kg_m2.push_back(inertia);
  inv_inertia_1_kg_m2.push_back(1.0 / inertia);
  material.push_back(init.material);
  id.push_back(next_id_);
  return next_id_++;
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  std::vector<Vec3> vec_scratch;
  std::vector<double> real_scratch;
  apply_order(position_m, order, vec_scratch);
  apply_order(velocity_m_s, order, vec_scratch);
  apply_order(angular_velocity_rad_s, order, vec_scratch);
  apply_order(force_N, order, vec_scratch);
  apply_order(torque_N_m, order, vec_scratch);
  apply_order(radius_m, order, real_scratch);
  apply_order(mass_kg, order, real_scratch);
  apply_order(inv_mass_1_kg, order, real_scratch);
  apply_order(inertia_kg_m2, order, real_scratch);
  apply_order(inv_inertia_1_kg_m2, order, real_scratch);
  std::vector<std::int32_t> int_scratch;
  apply_order(material, order, int_scratch);
  std::vector<std::uint32_t> id_scratch;
  apply_order(id, order, id_scratch);
}

namespace {
template <class Visit>
void for_each_array(Visit&& visit, auto& p) {
  visit(p.position_m), visit(p.velocity_m_s), visit(p.angular_velocity_rad_s), visit(p.force_N);
  visit(p.torque_N_m), visit(p.radius_m), visit(p.mass_kg), visit(p.inv_mass_1_kg);
  visit(p.inertia_kg_m2), visit(p.inv_inertia_1_kg_m2), visit(p.material), visit(p.id);
}
}  // namespace

void ParticleStore::remove(std::size_t i) {
  for_each_array([&](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(i)); }, *this);
}

void ParticleStore::save(ByteWriter& out) const {
  for_each_array([&](const auto& v) { out.put_vector(v); }, *this);
  out.put(next_id_);
}

void ParticleStore::load(ByteReader& in) {
  for_each_array([&](auto& v) { in.get_vector(v); }, *this);
  in.get(next_id_);
  for (std::uint32_t i : id)
    if (i >= next_id_) in.fail("a particle id past the next one");
  for (const auto* v : {&radius_m, &mass_kg, &inv_mass_1_kg, &inertia_kg_m2, &inv_inertia_1_kg_m2})
    if (v->size() != id.size()) in.fail("particle arrays of different lengths");
  for (const auto* v : {&position_m, &velocity_m_s, &angular_velocity_rad_s, &force_N, &torque_N_m})
    if (v->size() != id.size()) in.fail("particle arrays of different lengths");
  if (material.size() != id.size()) in.fail("particle arrays of different lengths");
}

}  // namespace stirdem
