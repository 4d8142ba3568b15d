#include "measure/measure.hpp"

#include <cmath>
#include <stdexcept>

#include <algorithm>
#include <array>

#include "contact/kernels.hpp"
#include "contact/submodels/registry.hpp"
#include "model/servo_terms.hpp"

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

namespace {

/// The overlap of touching pair k [m] (<= 0: apart after all).
double pair_overlap_m(const SimState& s, std::size_t k) {
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  const Index i = pc.i[k], j = pc.j[k];
  const Vec3 shift = s.domain.cell_m * Vec3((pc.image[k] / 9) - 1, (pc.image[k] / 3) % 3 - 1, pc.image[k] % 3 - 1);
  return p.radius_m[i] + p.radius_m[j] - (p.position(j) - p.position(i) + shift).norm();
}

/// Under a dialect: what the chosen sub-models store, where they say.
double dialect_elastic_energy_J(const CompiledModel& m, const SimState& s) {
  using contact::SubModelKind;
  const ContactLawOptions& law = m.spec.law;
  const contact::SubModelInfo& normal = contact::chosen_sub_model(law.dialect, law.sub_models, SubModelKind::kNormal);
  const contact::SubModelInfo& tangential =
      contact::chosen_sub_model(law.dialect, law.sub_models, SubModelKind::kTangential);
  const contact::SubModelInfo& rolling = contact::chosen_sub_model(law.dialect, law.sub_models, SubModelKind::kRolling);
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  const std::size_t n = m.spec.species.size();
  double energy = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] != 1) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const double delta = pair_overlap_m(s, k);
    if (delta <= 0) continue;
    const DialectPairParameters& c = m.spec.dialect_pairs[p.species[i] * n + p.species[j]];
    const double r_eff = p.radius_m[i] * p.radius_m[j] / (p.radius_m[i] + p.radius_m[j]);
    if (normal.energy_J) energy += normal.energy_J(c.normal.data(), delta, r_eff);
    const double s2 = pc.shear_x[k] * pc.shear_x[k] + pc.shear_y[k] * pc.shear_y[k] + pc.shear_z[k] * pc.shear_z[k];
    if (tangential.energy_J) energy += tangential.energy_J(c.tangential.data(), s2, r_eff);
    if (rolling.energy_J && !pc.roll_x.empty()) {
      const double a2 = pc.roll_x[k] * pc.roll_x[k] + pc.roll_y[k] * pc.roll_y[k] + pc.roll_z[k] * pc.roll_z[k];
      energy += rolling.energy_J(c.rolling.data(), a2, r_eff);
    }
  }
  return energy;
}

}  // namespace

double elastic_energy_J(const CompiledModel& m, const SimState& s) {
  if (m.spec.law.dialect != Dialect::kLsDyna) return dialect_elastic_energy_J(m, s);
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  const std::size_t n = m.spec.species.size();
  double energy = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] != 1) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const double delta = pair_overlap_m(s, k);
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

double potential_energy_J(const CompiledModel& m, const SimState& s) {
  const ParticleArrays& p = s.particles;
  double energy = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed[i]) energy -= p.mass_kg[i] * m.spec.gravity_m_s2.dot(p.position(i));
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

double mechanical_coordination_number(const SimState& s) {
  // Removing a rattler can make a neighbour a rattler: iterate to a fixed point.
  const std::size_t n = s.particles.size();
  std::vector<int> count(n, 0);
  std::vector<std::uint8_t> active(s.pairs.size(), 0);
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    if (s.pairs.touching[k] != 1) continue;
    active[k] = 1;
    ++count[s.pairs.i[k]], ++count[s.pairs.j[k]];
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (!active[k]) continue;
      const Index i = s.pairs.i[k], j = s.pairs.j[k];
      if (count[i] < 2 || count[j] < 2) {
        active[k] = 0, --count[i], --count[j], changed = true;
      }
    }
  }
  std::size_t contacts = 0, members = 0;
  for (std::size_t k = 0; k < active.size(); ++k) contacts += active[k];
  for (std::size_t i = 0; i < n; ++i) members += count[i] >= 2;
  return members ? 2.0 * double(contacts) / double(members) : 0.0;
}

StressReport average_stress(const SimState& s, double volume_m3) {
  if (!s.record_pair_forces) throw std::logic_error("average_stress needs SimState::record_pair_forces");
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  // Per owner: 6 stress sums, 3 stiffness sums, |f| sum, count, 3 viscosity sums.
  constexpr int kStride = 14;
  thread_local std::vector<double> sums;
  sums.assign(std::size_t(n) * kStride, 0.0);
  std::array<Vec3, 27> shift;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) shift[(a + 1) * 9 + (b + 1) * 3 + (c + 1)] = s.domain.cell_m * Vec3(a, b, c);
  double* out = sums.data();
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double* o = out + kStride * i;
    for (std::uint32_t k = pc.owner_offsets[i]; k < pc.owner_offsets[i + 1]; ++k) {
      if (pc.touching[k] == 0) continue;
      const Index j = pc.j[k];
      const Vec3 l = p.position(j) - p.position(Index(i)) + shift[pc.image[k]];
      const Vec3 f = pc.load[k].force();
      // The servo's terms (model/servo_terms.hpp), as the force stage sums them.
      double term[kServoColumns];
      servo_terms(l.x(), l.y(), l.z(), l.x() * l.x() + l.y() * l.y() + l.z() * l.z(), f.x(), f.y(), f.z(),
                  pc.load[k].stiffness_N_m, pc.load[k].normal_damping_Ns_m, term);
      o[0] += term[0], o[1] += term[1], o[2] += term[2];
      o[3] += 0.5 * (f.x() * l.y() + f.y() * l.x());
      o[4] += 0.5 * (f.x() * l.z() + f.z() * l.x());
      o[5] += 0.5 * (f.y() * l.z() + f.z() * l.y());
      if (pc.touching[k] == 1) {
        o[6] += term[kServoStiffnessColumn], o[7] += term[kServoStiffnessColumn + 1],
            o[8] += term[kServoStiffnessColumn + 2];
        o[11] += term[kServoViscosityColumn], o[12] += term[kServoViscosityColumn + 1],
            o[13] += term[kServoViscosityColumn + 2];
        o[9] += f.norm();
        o[10] += 1.0;
      }
    }
    // Kinetic part.
    const double m = p.mass_kg[i];
    o[0] += m * p.vx[i] * p.vx[i], o[1] += m * p.vy[i] * p.vy[i], o[2] += m * p.vz[i] * p.vz[i];
    o[3] += m * p.vx[i] * p.vy[i], o[4] += m * p.vx[i] * p.vz[i], o[5] += m * p.vy[i] * p.vz[i];
  }
  double t[kStride] = {};
  for (std::ptrdiff_t i = 0; i < n; ++i)
    for (int c = 0; c < kStride; ++c) t[c] += out[kStride * i + c];
  StressReport r;
  const double inv_v = 1.0 / volume_m3;
  r.stress_Pa << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
  r.stress_Pa *= inv_v;
  r.axial_stiffness_Pa = Vec3(t[6], t[7], t[8]) * inv_v;
  r.axial_viscosity_Pa_s = Vec3(t[11], t[12], t[13]) * inv_v;
  r.mean_contact_force_N = t[10] > 0 ? t[9] / t[10] : 0.0;
  return r;
}

ServoReading servo_reading_of(const StressReport& r) {
  return {r.stress_Pa.diagonal(), r.axial_stiffness_Pa, r.axial_viscosity_Pa_s};
}

ServoReading servo_reading(const SimState& s, double volume_m3) {
  if (!s.record_pair_forces) throw std::logic_error("servo_reading needs SimState::record_pair_forces");
  const ParticleArrays& p = s.particles;
  const std::size_t n = p.size();
  if (!s.servo_sums_current || s.servo_sums.size() != n * kServoColumns)
    return servo_reading_of(average_stress(s, volume_m3));
  // The sums average_stress() forms, in its order: per owner its pairs then
  // its kinetic part, then the owners in index order.
  double t[kServoColumns] = {};
  const double* o = s.servo_sums.data();
  for (std::size_t i = 0; i < n; ++i, o += kServoColumns) {
    const double m = p.mass_kg[i];
    t[0] += o[0] + m * p.vx[i] * p.vx[i], t[1] += o[1] + m * p.vy[i] * p.vy[i], t[2] += o[2] + m * p.vz[i] * p.vz[i];
    for (int c = kServoStiffnessColumn; c < kServoColumns; ++c) t[c] += o[c];
  }
  const double inv_v = 1.0 / volume_m3;
  return {Vec3(t[0], t[1], t[2]) * inv_v, Vec3(t[3], t[4], t[5]) * inv_v, Vec3(t[6], t[7], t[8]) * inv_v};
}

double unbalanced_force_ratio(const CompiledModel& m, const SimState& s, double mean_contact_force_N) {
  const ParticleArrays& p = s.particles;
  double total = 0;
  std::size_t mobile = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    const Vec3 f = Vec3(p.fx[i], p.fy[i], p.fz[i]) + p.mass_kg[i] * m.spec.gravity_m_s2;
    total += f.norm();
    ++mobile;
  }
  if (mobile == 0 || !(mean_contact_force_N > 0)) return 0.0;
  return total / double(mobile) / mean_contact_force_N;
}

double capillary_suction_Pa(const CompiledModel& m, const SimState& s, double volume_m3) {
  if (!m.features.capillary || s.pairs.bridge.empty() || !(volume_m3 > 0)) return 0.0;
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  std::array<Vec3, 27> shift;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) shift[(a + 1) * 9 + (b + 1) * 3 + (c + 1)] = s.domain.cell_m * Vec3(a, b, c);
  double sum = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] == 0 || !pc.bridge[k]) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const PairConstants& c = m.pair_table[p.species[i] * m.spec.species.size() + p.species[j]];
    if (c.capillary_volume_factor <= 0) continue;
    const double ri = p.radius_m[i], rj = p.radius_m[j];
    const double l = (p.position(j) - p.position(i) + shift[pc.image[k]]).norm();
    const double volume = c.capillary_volume_factor * (ri * ri * ri + rj * rj * rj);
    const double r_harm = 2 * ri * rj / (ri + rj);
    sum += contact::capillary_attraction(c.capillary_force_N_m, volume, r_harm, std::max(0.0, l - ri - rj)) * l;
  }
  return sum / (3 * volume_m3);
}

}  // namespace soilunit
