// Step 1 of the membrane triaxial test (lab/membrane_triaxial.hpp): the
// specimen mapped into the chamber, a cylinder carved from a periodic
// specimen or a deposited one as it lies, and fitted into a rigid,
// servo-held mould at its own mean stress. Internal to the membrane test.
#pragma once

#include "lab/membrane_triaxial.hpp"

namespace soilunit::lab {

/// A non-periodic box around the chamber with room for the barrel.
void fit_domain(SimState& s, double reach_m, double z_low_m, double z_high_m);

/// A rigid plate at height z_m facing `normal`, of species 0.
WallSpec plate(const char* name, double z_m, const Vec3& normal);

/// The chamber's specimen: its lowest point at z = 0, at rest against no walls.
struct ChamberedSpecimen {
  SimState state;
  double radius_m;  ///< the mould's final radius
  GrainScale scale;
};

/// Carves (a periodic specimen) or takes (a deposited one), then fits the
/// specimen into the mould at its own mean stress, at most sigma3_Pa;
/// records the mould stage in t.
ChamberedSpecimen chamber_specimen(const SimModel& base, const SimState& specimen, double container_radius_m,
                                   double sigma3_Pa, const MembraneTriaxialSettings& c, MembraneTriaxialTest& t);

}  // namespace soilunit::lab
