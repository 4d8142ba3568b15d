// The simulation domain: a parallelepiped (origin + three edge vectors) that is
// periodic along any subset of its axes and may deform homogeneously.
//
// Why a general parallelepiped: the periodic triaxial test needs homogeneous
// cell deformation (axial strain, lateral servo, possibly shear), and one
// description serves both the box of an ordinary scene and a deforming
// periodic cell. Particles move with the cell's affine flow
// x' = L x (L = velocity gradient, 1/s) plus their own velocity; the velocity
// arrays hold only the part relative to that flow, so a contact's relative
// velocity gains L * (x_j - x_i) (see forces.cpp).
//
// Along a non-periodic axis the domain is a bounding box: a particle leaving
// it stops the run with a clear error (documented in configs/README.md).
#pragma once

#include <array>

#include "core/types.hpp"

namespace soilunit {

struct Domain {
  Vec3 origin_m = Vec3::Zero();
  Mat3 cell_m = Mat3::Identity();  ///< columns: edge vectors a, b, c [m]
  std::array<bool, 3> periodic = {false, false, false};
  Mat3 velocity_gradient_1_s = Mat3::Zero();  ///< L; the cell evolves as dH/dt = L H

  /// Fractional coordinates s = H^-1 (x - origin).
  Vec3 fractional(const Vec3& x) const { return cell_m.inverse() * (x - origin_m); }
  /// Distance between the two faces normal to axis k (the cell's width there) [m].
  double width(int axis) const;
  /// The cell's volume [m^3].
  double volume_m3() const { return std::abs(cell_m.determinant()); }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  bool deforming() const { return !velocity_gradient_1_s.isZero(0.0); }
};

}  // namespace soilunit
