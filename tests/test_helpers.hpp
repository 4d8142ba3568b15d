// Helpers shared by the verification tests: one relative-tolerance check and
// a few lines of scene building, so each test reads as "the scene, the closed
// form, the tolerance and why".
//
// Scenes are built programmatically (SimModel + SimState). Particle arrays
// are re-sorted at every neighbor rebuild, so everything here refers to a
// particle by its stable id, never by an index kept across steps.
#pragma once

#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "measure/measure.hpp"
#include "step/simulation.hpp"

namespace soilunit::test {

/// EXPECT |actual - expected| <= tol |expected|, with a message that names
/// the quantity and prints both numbers and the relative error.
inline void expect_rel(double expected, double actual, double tol, const std::string& what) {
  const double err = std::abs(actual - expected);
  const double rel = expected != 0.0 ? err / std::abs(expected) : err;
  EXPECT_LE(err, tol * std::abs(expected))
      << what << ": expected " << expected << ", got " << actual << " (relative error " << rel << ", allowed "
      << tol << ")";
}

/// EXPECT |actual - expected| <= tol (an absolute band, for quantities that can be ~0).
inline void expect_abs(double expected, double actual, double tol, const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), tol)
      << what << ": expected " << expected << ", got " << actual << " (absolute error "
      << std::abs(actual - expected) << ", allowed " << tol << ")";
}

/// Runs the engine on one thread for the rest of the test. The verification
/// scenes hold 1 to 1,000 spheres: there OpenMP only adds barriers, and under a
/// parallel ctest on a 2-core machine oversubscribed barriers cost milliseconds
/// per step (seen: 45 us/step serial vs 2.2 ms/step on 2 busy cores for the
/// 1,000-sphere gas). Results do not depend on the thread count (forces.cpp).
inline void use_one_thread() { omp_set_num_threads(1); }

/// Prints a measured number when SOILUNIT_TEST_VERBOSE is set (for reports
/// and tolerance reviews); silent otherwise.
inline void note(const std::string& line) {
  if (std::getenv("SOILUNIT_TEST_VERBOSE")) std::printf("  [measured] %s\n", line.c_str());
}

/// A number in %.6g, for messages and notes.
inline std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

/// Mass of a sphere [kg].
inline double sphere_mass(double density_kg_m3, double radius_m) {
  return density_kg_m3 * 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
}

/// A scene under construction: model + state with convenience setters.
struct Scene {
  SimModel model;
  SimState state;

  /// n species with the library defaults (rho 2650, E 1.724e8, nu 0.17) and
  /// every pair set to `pair` (NormK 1, ShearK 2/7, everything else 0 by default).
  explicit Scene(std::size_t n_species = 1, const PairCoefficients& pair = zero_pair()) {
    model.species.resize(n_species);
    for (std::size_t k = 0; k < n_species; ++k) model.species[k].name = std::string("s").append(std::to_string(k));
    model.pair_coefficients.assign(n_species * n_species, pair);
  }

  /// NormK 1, ShearK 2/7 (must be > 0), all damping, friction and cohesion zero.
  static PairCoefficients zero_pair() {
    PairCoefficients c;
    c.norm_k = 1.0;
    c.shear_k = 2.0 / 7.0;
    return c;
  }

  PairCoefficients& pair(std::size_t a = 0, std::size_t b = 0) {
    return model.pair_coefficients[a * model.species.size() + b];
  }

  /// Appends a sphere with the given velocity and spin; returns its id.
  ParticleId add_sphere(ParticleId id, const Vec3& position_m, double radius_m, bool fixed = false,
                        const Vec3& velocity = Vec3::Zero(), const Vec3& spin = Vec3::Zero(),
                        std::uint16_t species = 0) {
    const Species& sp = model.species[species];
    state.particles.add(id, species, position_m, radius_m, sp.density_kg_m3, sp.bulk_modulus_Pa(), fixed);
    const Index i = static_cast<Index>(state.particles.size() - 1);
    state.particles.set_velocity(i, velocity);
    state.particles.set_angular_velocity(i, spin);
    return id;
  }

  /// Axis-aligned domain [lo, hi], periodic along the flagged axes.
  void box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic = {false, false, false}) {
    state.domain.origin_m = lo;
    state.domain.cell_m = (hi - lo).asDiagonal();
    state.domain.periodic = periodic;
  }
};

inline Vec3 position_of(const SimState& s, ParticleId id) { return s.particles.position(s.particles.index_of(id)); }
inline Vec3 velocity_of(const SimState& s, ParticleId id) { return s.particles.velocity(s.particles.index_of(id)); }
inline Vec3 spin_of(const SimState& s, ParticleId id) {
  return s.particles.angular_velocity(s.particles.index_of(id));
}
inline Vec3 force_on(const SimState& s, ParticleId id) {
  const Index i = s.particles.index_of(id);
  return {s.particles.fx[i], s.particles.fy[i], s.particles.fz[i]};
}

/// Linear k_N of two like spheres of one species with NormK 1 (Eqn 2.4.1.1):
/// K R K R / (K R + K R) = K R / 2. Also k_N of a sphere on a wall (image sphere).
inline double like_pair_stiffness(const Species& s, double radius_m) { return 0.5 * s.bulk_modulus_Pa() * radius_m; }

}  // namespace soilunit::test
