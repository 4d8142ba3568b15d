// Peak strength of regular packings in the periodic triaxial test against the
// closed forms of Rowe (rhombic, Eqn 3.2.5.1) and Thornton (FCC, Eqn 3.2.5.2),
// report Sec. 3.2.5, for mu = 0.1 and 0.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../test_helpers.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/regular_packings.hpp"

namespace soilunit {
namespace {

using lab::RegularPacking;

struct Case {
  RegularPacking packing;
  double mu;
};

/// Consolidates the lattice at 100 kPa and shears it to 2% axial strain;
/// returns the peak s1/s3.
double peak_stress_ratio(const Case& c) {
  Species glass;
  glass.name = "glass";
  glass.density_kg_m3 = 2650;
  // Stiff grains keep the overlap, and so the change of contact angles
  // before peak, at ~0.02% of R (k_N ~ 6e6 N/m against ~1 N contact forces).
  glass.youngs_modulus_Pa = 1e10;
  glass.poisson_ratio = 0.2;
  const double radius = 0.0025;
  SimModel model;
  model.species = {glass};
  PairCoefficients pc;
  pc.norm_k = 1.0;
  pc.shear_k = 0.5;
  pc.ndamp = 0.7;
  pc.tdamp = 0.4;
  pc.mu_sliding = c.mu;
  model.pair_coefficients = {pc};
  model.time_step_factor = 0.3;
  Simulation sim(std::move(model), lab::make_regular_packing(c.packing, glass, radius,
                                                                     c.packing == RegularPacking::kRhombic
                                                                         ? std::array<int, 3>{4, 2, 2}
                                                                         : std::array<int, 3>{2, 2, 2}));
  lab::CompressionSettings consolidation;
  consolidation.pressure_Pa = 100e3;
  // Consolidation is setup here, not a claim: s1/s3 does not depend on the
  // stress level and is computed from the measured stresses. The rhombic
  // lattice stalls about 1% from isotropic under the servo (its layers lock
  // by friction before the axes equalise), so its convergence is not asserted.
  consolidation.stress_tolerance = 0.02;
  consolidation.unbalanced_force_tolerance = 1e-3;
  consolidation.max_steps = 200000;
  lab::compress_isotropically(sim, consolidation);
  lab::TriaxialSettings shear;
  shear.confining_Pa = 100e3;
  shear.inertial_number = 1e-4;
  shear.max_axial_strain = 0.005;  // both lattices peak below 0.3%
  shear.record_every_strain = 2e-5;
  const lab::TriaxialRun run = lab::shear_triaxial(sim, shear);
  double best = 0;
  for (const lab::TriaxialPoint& p : run.curve) best = std::max(best, p.sigma_axial_Pa / p.sigma_lateral_Pa);
  test::note("packing " + std::to_string(int(c.packing)) + " mu " + test::num(c.mu) + ": peak s1/s3 " +
             test::num(best) + " vs closed form " + test::num(lab::closed_form_stress_ratio(c.packing, c.mu)) +
             ", steps " + std::to_string(run.steps));
  return best;
}

TEST(RegularPackings, PeakStrengthMatchesClosedForms) {
  test::use_one_thread();
  for (double mu : {0.1, 0.3}) {
    const double fcc = peak_stress_ratio({RegularPacking::kFccCubeAxis, mu});
    const double rhombic = peak_stress_ratio({RegularPacking::kRhombic, mu});
    // 0.5%: the closed forms assume rigid spheres. Here the overlap is
    // delta/R ~ 2e-4, which turns the contact normals by ~2e-4 rad before
    // peak and changes the ratio by a few times that; the dashpots at an
    // inertial number of 1e-4 add O(1e-4). Measured: within 0.07% for all
    // four cases; 0.5% keeps a margin and is still 100 times tighter than the
    // gap between the two packings.
    test::expect_rel(lab::closed_form_stress_ratio(RegularPacking::kFccCubeAxis, mu), fcc, 0.005, "FCC s1/s3");
    test::expect_rel(lab::closed_form_stress_ratio(RegularPacking::kRhombic, mu), rhombic, 0.005, "rhombic s1/s3");
    EXPECT_GT(rhombic, fcc) << "rhombic must be stronger than FCC at mu " << mu;
  }
}

}  // namespace
}  // namespace soilunit
