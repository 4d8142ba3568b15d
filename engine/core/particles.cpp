#include "core/particles.hpp"

#include <stdexcept>
#include <string>

namespace soilunit {

void ParticleArrays::add(ParticleId pid, std::uint16_t species_index, const Vec3& position_m,
                         double radius, double density_kg_m3, double bulk_modulus_Pa, bool is_fixed) {
  x.push_back(position_m.x());
  y.push_back(position_m.y());
  z.push_back(position_m.z());
  for (auto* column : {&vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) column->push_back(0.0);
  radius_m.push_back(radius);
  const double mass = density_kg_m3 * 4.0 / 3.0 * kPi * radius * radius * radius;
  const double inertia = 0.4 * mass * radius * radius;  // solid sphere, I = 2/5 m R^2
  mass_kg.push_back(mass);
  inv_mass_1_kg.push_back(is_fixed ? 0.0 : 1.0 / mass);
  inv_inertia_1_kgm2.push_back(is_fixed ? 0.0 : 1.0 / inertia);
  bulk_radius_N_m.push_back(bulk_modulus_Pa * radius);
  species.push_back(species_index);
  id.push_back(pid);
  fixed.push_back(is_fixed ? 1 : 0);
}

namespace {
template <class T>
void apply_order(std::vector<T>& column, const std::vector<Index>& order, std::vector<T>& scratch) {
  scratch.resize(column.size());
  const std::ptrdiff_t n = std::ptrdiff_t(order.size());
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (std::ptrdiff_t k = 0; k < n; ++k) scratch[k] = column[order[k]];
  column.swap(scratch);
}
}  // namespace

void ParticleArrays::permute(const std::vector<Index>& order) {
  std::vector<double> scratch;
  for (auto* column : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius_m,
                       &mass_kg, &inv_mass_1_kg, &inv_inertia_1_kgm2, &bulk_radius_N_m})
    apply_order(*column, order, scratch);
  std::vector<std::uint16_t> s16;
  apply_order(species, order, s16);
  std::vector<ParticleId> s32;
  apply_order(id, order, s32);
  std::vector<std::uint8_t> s8;
  apply_order(fixed, order, s8);
}

Index ParticleArrays::index_of(ParticleId pid) const {
  for (std::size_t i = 0; i < id.size(); ++i)
    if (id[i] == pid) return static_cast<Index>(i);
  throw std::out_of_range("no particle with id " + std::to_string(pid));
}

}  // namespace soilunit
