// Particle state as structure-of-arrays.
//
// Hot columns (positions, velocities, forces, radii, inverse masses) are what
// the force and integration loops touch; the id column is cold and lets
// everything outside the time loop refer to a particle by a stable identity,
// because the arrays are re-sorted in space at every neighbor-list rebuild for
// memory locality. Per particle: 22 doubles + 4 + 2 + 1 bytes of hot data.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace soilunit {

struct ParticleArrays {
  std::vector<double> x, y, z;     ///< position [m]
  std::vector<double> vx, vy, vz;  ///< velocity relative to the cell's affine flow [m/s]
  std::vector<double> wx, wy, wz;  ///< angular velocity [rad/s]
  std::vector<double> fx, fy, fz;  ///< force, contacts only [N]
  std::vector<double> tx, ty, tz;  ///< torque, contacts only [N m]
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> inv_mass_1_kg;       ///< 0 for a fixed particle
  std::vector<double> inv_inertia_1_kgm2;  ///< 0 for a fixed particle
  std::vector<double> bulk_radius_N_m;     ///< K_i R_i, the per-particle factor of Eqn 2.4.1.1 [N/m]
  std::vector<std::uint16_t> species;
  std::vector<ParticleId> id;
  std::vector<std::uint8_t> fixed;  ///< 1: fully restrained (no motion, infinite mass)

  std::size_t size() const { return x.size(); }

  /// Appends one sphere at rest. bulk_modulus_Pa is its species' K.
  void add(ParticleId pid, std::uint16_t species_index, const Vec3& position_m, double radius,
           double density_kg_m3, double bulk_modulus_Pa, bool is_fixed);

  /// Reorders every column so that new position k holds old position order[k].
  void permute(const std::vector<Index>& order);

  Vec3 position(Index i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(Index i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(Index i) const { return {wx[i], wy[i], wz[i]}; }
  void set_velocity(Index i, const Vec3& v) { vx[i] = v.x(); vy[i] = v.y(); vz[i] = v.z(); }
  void set_angular_velocity(Index i, const Vec3& w) { wx[i] = w.x(); wy[i] = w.y(); wz[i] = w.z(); }
  void set_position(Index i, const Vec3& p) { x[i] = p.x(); y[i] = p.y(); z[i] = p.z(); }

  /// Position of the particle with stable id pid (linear search; cold paths only).
  Index index_of(ParticleId pid) const;
};

}  // namespace soilunit
