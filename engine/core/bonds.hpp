// Bonds and pressure faces: what a flexible membrane of bonded spheres needs
// (report Sec. 3.3.2, Table 3.3.2.1), kept generic so any scene may use them.
//
// A bond is a linear spring–dashpot along the line between two particles'
// centres, with its own rest length, in tension and compression or (a
// wrinkling sheet) in tension only. A net of bonds on the edges of a
// triangulation is rigid in its plane and has no bending stiffness: a
// membrane. A pressure face is a triangle of three particles loaded by a
// uniform pressure on its flat area; a closed set of faces is a pressure
// boundary whose enclosed volume can be measured.
//
// Both refer to particles by stable id (the arrays are re-sorted in space):
// the force stage maps ids to positions once per neighbor rebuild. They read
// positions and velocities as stored, so a scene with bonds or faces must
// not be periodic (no images) or deforming (no affine flow): checked.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/types.hpp"

namespace soilunit {

struct Bond {
  ParticleId a = 0, b = 0;
  double rest_length_m = 0;     ///< > 0
  double stiffness_N_m = 0;     ///< normal bond stiffness k_b, > 0
  double damping_ratio = 0;     ///< fraction of critical, c = 2 zeta sqrt(m_eff k_b), [0, 1]
  bool tension_only = false;    ///< no force below the rest length (a sheet that wrinkles)
};

/// Triangle (a, b, c) counter-clockwise seen from the side the pressure comes
/// from: (x_b - x_a) x (x_c - x_a) points there, and the pressure pushes the
/// other way.
struct PressureFace {
  ParticleId a = 0, b = 0, c = 0;
};

/// Where each particle id sits in the arrays now (kUnmapped: no such id).
struct IdMap {
  static constexpr Index kUnmapped = std::numeric_limits<Index>::max();
  std::vector<Index> index_of_id;
  std::uint64_t built_at_rebuild = std::numeric_limits<std::uint64_t>::max();
};

}  // namespace soilunit
