#include "core/measure.hpp"

#include <cmath>

#include "contact/kernels.hpp"

namespace soilunit {

EnergyReport kinetic_energy(const SimState& s) {
  const ParticleArrays& p = s.particles;
  EnergyReport e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    e.translational_J += 0.5 * p.mass_kg[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    const double inertia = 1.0 / p.inv_inertia_1_kgm2[i];
    e.rotational_J += 0.5 * inertia * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return e;
}

double elastic_energy_J(const SimModel& m, const SimState& s) {
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  const std::size_t n = m.species.size();
  double energy = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] != 1) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const Vec3 shift = s.domain.cell_m * Vec3((pc.image[k] / 9) - 1, (pc.image[k] / 3) % 3 - 1, pc.image[k] % 3 - 1);
    const Vec3 dx = p.position(j) - p.position(i) + shift;
    const double delta = p.radius_m[i] + p.radius_m[j] - dx.norm();
    if (delta <= 0) continue;
    const PairConstants& c = m.pair_table[p.species[i] * n + p.species[j]];
    const double shear2 = pc.shear_x[k] * pc.shear_x[k] + pc.shear_y[k] * pc.shear_y[k] + pc.shear_z[k] * pc.shear_z[k];
    if (m.features.hertz) {
      const double r_star = p.radius_m[i] * p.radius_m[j] / (p.radius_m[i] + p.radius_m[j]);
      energy += 8.0 / 15.0 * c.hertz_E_star_Pa * std::sqrt(r_star) * std::pow(delta, 2.5);
      continue;  // the Mindlin spring has no simple potential; normal part only
    }
    const double k_n =
        contact::linear_normal_stiffness(c.norm_k_factor, c.absolute_kn_N_m, p.bulk_radius_N_m[i], p.bulk_radius_N_m[j]);
    const double k_t = c.shear_k * k_n;
    energy += 0.5 * k_n * delta * delta + 0.5 * k_t * shear2;
    if (!pc.roll_x.empty()) {
      const double r_eff = p.radius_m[i] * p.radius_m[j] / (p.radius_m[i] + p.radius_m[j]);
      const double a2 = pc.roll_x[k] * pc.roll_x[k] + pc.roll_y[k] * pc.roll_y[k] + pc.roll_z[k] * pc.roll_z[k];
      energy += 0.5 * k_t * r_eff * r_eff * a2;
    }
  }
  return energy;
}

double potential_energy_J(const SimModel& m, const SimState& s) {
  const ParticleArrays& p = s.particles;
  double energy = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed[i]) energy -= p.mass_kg[i] * m.gravity_m_s2.dot(p.position(i));
  return energy;
}

Vec3 total_momentum_kg_m_s(const SimState& s) {
  const ParticleArrays& p = s.particles;
  Vec3 total = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed[i]) total += p.mass_kg[i] * p.velocity(i);
  return total;
}

std::size_t touching_pairs(const SimState& s) {
  std::size_t count = 0;
  for (std::uint8_t t : s.pairs.touching) count += t == 1;
  return count;
}

double coordination_number(const SimState& s) {
  return s.particles.size() ? 2.0 * double(touching_pairs(s)) / double(s.particles.size()) : 0.0;
}

std::vector<int> contacts_per_particle(const SimState& s) {
  std::vector<int> count(s.particles.size(), 0);
  for (std::size_t k = 0; k < s.pairs.size(); ++k)
    if (s.pairs.touching[k] == 1) ++count[s.pairs.i[k]], ++count[s.pairs.j[k]];
  for (std::size_t k = 0; k < s.wall_contacts.size(); ++k)
    if (s.wall_contacts.touching[k]) ++count[s.wall_contacts.particle[k]];
  return count;
}

}  // namespace soilunit
