// Measurements taken between steps, as their own stage over the state, so
// they do not depend on thread order. The one exception, the servo's reading,
// uses sums the force stage forms per owner, in the same order for any
// thread count.
#pragma once

#include <vector>

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

struct EnergyReport {
  double translational_J = 0;
  double rotational_J = 0;
  double total_kinetic_J() const { return translational_J + rotational_J; }
};

EnergyReport kinetic_energy(const SimState& state);
/// Elastic energy stored in the linear normal and tangential springs and the
/// rolling springs of the current contacts [J] (for energy-conservation checks).
double elastic_energy_J(const CompiledModel& model, const SimState& state);
/// Gravitational potential energy sum m g.x relative to the origin [J] (sign: -m g.x).
double potential_energy_J(const CompiledModel& model, const SimState& state);
Vec3 total_momentum_kg_m_s(const SimState& state);
/// Particle-particle contacts currently touching.
std::size_t touching_pairs(const SimState& state);
/// Mean particle-particle contacts per particle, 2 * touching / N (wall contacts excluded).
double coordination_number(const SimState& state);
/// Touching contacts (pairs and walls) of each particle, indexed like the particle arrays.
std::vector<int> contacts_per_particle(const SimState& state);
/// Mechanical coordination number (Thornton 2000): contacts per particle,
/// leaving out rattlers (particles with fewer than 2 contacts) and their contacts.
double mechanical_coordination_number(const SimState& state);

/// Average stress of a granular volume, compression positive (soil mechanics
/// sign convention), from the contact forces (Love–Weber) plus the kinetic
/// (momentum flux) part: sigma = 1/V [sum_c f_c (x) l_c + sum_p m_p v_p (x) v_p]
/// with f_c the force on j and l_c = x_j - x_i. Velocities are those relative
/// to the cell's affine flow. Walls are left out: a walled specimen's stress
/// comes from its boundary forces.
struct StressReport {
  Mat3 stress_Pa = Mat3::Zero();  ///< symmetric part, compression positive
  /// Estimate of d sigma_aa / d eps_aa of the contact network,
  /// 1/V sum_c k_N l_a^4 / l^2 [Pa], for stress servos (0 with no contacts).
  Vec3 axial_stiffness_Pa = Vec3::Zero();
  /// Same with the normal dashpots, 1/V sum_c c_N l_a^4 / l^2 [Pa s]: the
  /// viscous stress a strain rate L_aa adds at once (a servo must allow for it).
  Vec3 axial_viscosity_Pa_s = Vec3::Zero();
  /// Mean |contact force| over touching pairs [N] (0 with none).
  double mean_contact_force_N = 0;
};
/// Needs state.record_pair_forces (throws std::logic_error without it), and
/// the linear law for the stiffness and viscosity estimates (0 under Hertz).
/// Deterministic: per-owner sums in pair order, then owners in index order.
StressReport average_stress(const SimState& state, double volume_m3);

/// What a stress servo reads of the cell every step (lab/cell_servo.hpp):
/// average_stress()'s normal stresses, axial stiffness and viscosity.
struct ServoReading {
  Vec3 normal_stress_Pa = Vec3::Zero();  ///< sigma_aa, compression positive
  Vec3 axial_stiffness_Pa = Vec3::Zero();
  Vec3 axial_viscosity_Pa_s = Vec3::Zero();
  /// trace / 3, summed as Eigen's trace() of average_stress() sums it: x + (y + z).
  double mean_stress_Pa() const { return (normal_stress_Pa.x() + (normal_stress_Pa.y() + normal_stress_Pa.z())) / 3; }
};
ServoReading servo_reading_of(const StressReport& report);
/// The same numbers as servo_reading_of(average_stress(state, volume_m3)),
/// to the bit, from the sums the last force stage formed of its contacts
/// (SimState::servo_sums) and the current velocities: no sweep over the
/// pairs. Without those sums (the last force stage did not record pair
/// forces), that sweep. Needs state.record_pair_forces.
ServoReading servo_reading(const SimState& state, double volume_m3);

/// Unbalanced-force ratio: mean |net force| over the mobile particles divided
/// by the mean |contact force| (the usual quasi-static criterion; 0 when no
/// contact carries force). Gravity counts in the net force.
double unbalanced_force_ratio(const CompiledModel& model, const SimState& state, double mean_contact_force_N);

/// Mean tensile stress of the live capillary bridges in a volume, the
/// suction they add to the grains' effective stress: (1/3V) sum F_cap |l|
/// over bridged pairs (Love–Weber, Eqn 2.4.7.10's force at each pair's
/// separation; at contact its maximum 2 pi GAMMA cos(theta) R_harm) [Pa],
/// tension positive; 0 without capillarity. By Bishop's effective stress,
/// tau = (sigma_n + suction) tan(phi): an apparent cohesion suction tan(phi).
double capillary_suction_Pa(const CompiledModel& model, const SimState& state, double volume_m3);

}  // namespace soilunit
