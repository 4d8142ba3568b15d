// Measurements taken between steps, as their own stage over the state (never
// as side effects of the force loop), so they do not depend on thread order.
#pragma once

#include <vector>

#include "core/simulation.hpp"

namespace soilunit {

struct EnergyReport {
  double translational_J = 0;
  double rotational_J = 0;
  double total_kinetic_J() const { return translational_J + rotational_J; }
};

EnergyReport kinetic_energy(const SimState& state);
/// Elastic energy stored in the linear normal and tangential springs and the
/// rolling springs of the current contacts [J] (for energy-conservation checks).
double elastic_energy_J(const SimModel& model, const SimState& state);
/// Gravitational potential energy sum m g.x relative to the origin [J] (sign: -m g.x).
double potential_energy_J(const SimModel& model, const SimState& state);
Vec3 total_momentum_kg_m_s(const SimState& state);
/// Particle-particle contacts currently touching.
std::size_t touching_pairs(const SimState& state);
/// Mean particle-particle contacts per particle, 2 * touching / N (wall contacts excluded).
double coordination_number(const SimState& state);
/// Touching contacts (pairs and walls) of each particle, indexed like the particle arrays.
std::vector<int> contacts_per_particle(const SimState& state);

}  // namespace soilunit
