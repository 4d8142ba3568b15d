// Megascopic assemblies (engine/assembly): tiling regions from a unit's
// packed periodic specimen, the composed model's coefficients, settling, and
// the geostatic measurement against the exact identity of a body at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "assembly/body.hpp"
#include "assembly/geostatic.hpp"
#include "assembly/region_fill.hpp"
#include "lab/lab_program.hpp"
#include "measure/measure.hpp"
#include "../test_helpers.hpp"

namespace soilunit::assembly {
namespace {

using test::note;
using test::num;

// A small unit: 300 spheres of the report's Table 3.4.1.2 material, packed
// isotropically at 10 kPa (the quickstart target's recipe).
lab::LabConfig small_unit(double mu_test) {
  const std::string text = R"({
    "specimen": {"particles": 300, "seed": 3, "grains": [
      {"name": "primary", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
    "packing": {"pressure_Pa": 10000,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
    "triaxial": {"confining_Pa": [100000], "max_axial_strain": 0.10,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": )" +
                           std::to_string(mu_test) + R"(}}
  })";
  return lab::parse_lab_config(text, "small_unit.json");
}

const lab::Specimen& small_tile() {
  static const lab::Specimen tile = [] {
    test::use_one_thread();
    return lab::pack_specimen(small_unit(0.5)).specimen;
  }();
  return tile;
}

double cell_width_m(const lab::Specimen& s, int axis) { return s.state.domain.cell_m(axis, axis); }

TEST(AssemblyTiling, APeriodicBoxAWholeNumberOfTilesWideHoldsEveryCopyAndDropsNone) {
  const lab::Specimen& tile = small_tile();
  const double wx = cell_width_m(tile, 0), wy = cell_width_m(tile, 1), wz = cell_width_m(tile, 2);
  ASSERT_GT(largest_overlap_m(tile.state), 0.0);  // a packed specimen's contacts overlap
  Container c;
  c.shape = ContainerShape::kPeriodicBox;
  c.size_x_m = 2 * wx, c.size_y_m = 2 * wy, c.height_m = 2 * wz + 0.01;
  RegionBox box{Vec3(-wx, -wy, 0.005), Vec3(wx, wy, 0.005 + 2 * wz)};
  std::vector<PlacedSphere> placed;
  tile_region(tile.state, box.lo_m, box, c, 0, 0, placed);
  // Eight copies of the cell exactly: each sphere once per copy (the box is
  // half-open, so no sphere is counted on two faces).
  EXPECT_EQ(placed.size(), 8 * tile.state.particles.size());
  // The seams of a box two tiles wide are the specimen's own periodic joins.
  EXPECT_EQ(drop_seam_overlaps(placed, c, largest_overlap_m(tile.state) * (1 + 1e-9) + 1e-15), 0u);
  // Without the allowance the packing's own contacts across the seam would go.
  std::vector<PlacedSphere> strict = placed;
  EXPECT_GT(drop_seam_overlaps(strict, c, 0.0), 0u);
}

TEST(AssemblyTiling, RegionsInACylinderKeepTheirSpheresInsideAndApartAcrossTheirBoundary) {
  const lab::Specimen& tile = small_tile();
  Container c;
  c.shape = ContainerShape::kCylinder;
  c.radius_m = 0.06, c.height_m = 0.05;
  std::vector<PlacedSphere> placed;
  // The boundary at 0.0213 m cuts the tiles anywhere: its pairs are random.
  // Each region's tiles laid from its own corner: their patterns do not meet.
  tile_region(tile.state, Vec3(-0.06, -0.06, 0), {Vec3(-0.06, -0.06, 0), Vec3(0.06, 0.06, 0.0213)}, c, 0, 0, placed);
  tile_region(tile.state, Vec3(-0.06, -0.06, 0.0213), {Vec3(-0.06, -0.06, 0.0213), Vec3(0.06, 0.06, 0.05)}, c, 1, 1,
              placed);
  const std::size_t dropped = drop_seam_overlaps(placed, c, 0.0);
  note("cylinder two regions: " + std::to_string(placed.size()) + " kept, " + std::to_string(dropped) + " dropped");
  EXPECT_GT(dropped, 0u);
  for (const PlacedSphere& s : placed) {
    EXPECT_TRUE(sphere_inside(c, s.centre_m, s.radius_m));
    EXPECT_EQ(s.species, s.region);
  }
  std::size_t crossing_overlaps = 0;
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t j = i + 1; j < placed.size(); ++j)
      if (placed[i].region != placed[j].region &&
          (placed[i].centre_m - placed[j].centre_m).norm() < placed[i].radius_m + placed[j].radius_m)
        ++crossing_overlaps;
  EXPECT_EQ(crossing_overlaps, 0u);
}

TEST(AssemblyTiling, RegionsOfOneUnitTiledFromOneOriginJoinWithoutASeam) {
  const lab::Specimen& tile = small_tile();
  Container c;
  c.shape = ContainerShape::kCylinder;
  c.radius_m = 0.06, c.height_m = 0.05;
  std::vector<PlacedSphere> placed;
  const Vec3 origin = tiling_origin_m(c);
  tile_region(tile.state, origin, {Vec3(-0.06, -0.06, 0), Vec3(0.06, 0.06, 0.0213)}, c, 0, 0, placed);
  tile_region(tile.state, origin, {Vec3(-0.06, -0.06, 0.0213), Vec3(0.06, 0.06, 0.05)}, c, 1, 1, placed);
  // One pattern across the boundary: its pairs there are the tile's own contacts.
  EXPECT_EQ(drop_seam_overlaps(placed, c, largest_overlap_m(tile.state) * (1 + 1e-9) + 1e-15), 0u);
}

TEST(AssemblyBody, UnlikeUnitsMixByTheDocumentedRuleAndTheWallIsEachGrainsOwnMaterial) {
  AssemblySpec spec;
  spec.container.shape = ContainerShape::kPeriodicBox;
  spec.container.size_x_m = spec.container.size_y_m = 0.03, spec.container.height_m = 0.04;
  spec.units.push_back({"soft", small_unit(0.25), small_tile()});
  spec.units.push_back({"rough", small_unit(0.64), small_tile()});
  spec.regions.push_back({"lower", {Vec3(-0.015, -0.015, 0), Vec3(0.015, 0.015, 0.02)}, 0});
  spec.regions.push_back({"upper", {Vec3(-0.015, -0.015, 0.02), Vec3(0.015, 0.015, 0.04)}, 1});
  spec.settle.wall_mu_sliding = 0.1;
  const Body body = build_body(spec);
  ASSERT_EQ(body.model.species.size(), 3u);
  const auto& pc = body.model.pair_coefficients;
  EXPECT_DOUBLE_EQ(pc[0 * 3 + 0].mu_sliding, 0.25);
  EXPECT_DOUBLE_EQ(pc[1 * 3 + 1].mu_sliding, 0.64);
  EXPECT_DOUBLE_EQ(pc[0 * 3 + 1].mu_sliding, std::sqrt(0.25 * 0.64));  // geometric mean: 0.4
  EXPECT_DOUBLE_EQ(pc[1 * 3 + 0].mu_sliding, pc[0 * 3 + 1].mu_sliding);
  EXPECT_DOUBLE_EQ(pc[0 * 3 + 2].mu_sliding, 0.1);  // the wall's own friction, as the scene gave it
  EXPECT_DOUBLE_EQ(pc[2 * 3 + 1].ndamp, 0.7);      // otherwise the grain's self pair
  EXPECT_EQ(body.region_of_species, (std::vector<std::uint16_t>{0, 1, 2}));
  EXPECT_GT(body.state.particles.size(), 0u);
}

TEST(AssemblyBody, ADialectBodyIsMadeOfOneUnit) {
  AssemblySpec spec;
  lab::LabConfig lammps = small_unit(0.5);
  lammps.law.dialect = Dialect::kLammps;
  spec.units.push_back({"a", lammps, small_tile()});
  spec.units.push_back({"b", lammps, small_tile()});
  spec.regions.push_back({"lower", {Vec3(-1, -1, 0), Vec3(1, 1, 0.01)}, 0});
  spec.regions.push_back({"upper", {Vec3(-1, -1, 0.01), Vec3(1, 1, 0.02)}, 1});
  try {
    build_body(spec);
    ADD_FAILURE() << "a dialect body of two units was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("made of one soil unit"), std::string::npos) << e.what();
  }
}

// A periodic layer two tiles wide and three deep.
AssemblySpec periodic_layer_spec() {
  const lab::Specimen& tile = small_tile();
  AssemblySpec spec;
  spec.container.shape = ContainerShape::kPeriodicBox;
  spec.container.size_x_m = 2 * cell_width_m(tile, 0), spec.container.size_y_m = 2 * cell_width_m(tile, 1);
  spec.container.height_m = 3 * cell_width_m(tile, 2);
  spec.units.push_back({"unit", small_unit(0.5), tile});
  spec.regions.push_back({"layer",
                          {Vec3(-spec.container.size_x_m / 2, -spec.container.size_y_m / 2, 0),
                           Vec3(spec.container.size_x_m / 2, spec.container.size_y_m / 2, spec.container.height_m)},
                          0});
  spec.settle.unbalanced_force_tolerance = 1e-3;
  return spec;
}

struct SettledBody {
  Body body;
  lab::DepositionResult result;
};

// That layer settled at the material's stiffness (shared: 20 s of settling).
const SettledBody& settled_periodic_layer() {
  static const SettledBody settled = [] {
    test::use_one_thread();
    const AssemblySpec spec = periodic_layer_spec();
    SettledBody out{build_body(spec), {}};
    out.result = settle_body(out.body, spec.settle);
    return out;
  }();
  return settled;
}

double sum_mzz_over_g_sum_mz(const SimState& s, double gravity_m_s2) {
  const std::vector<Mat3> moments = particle_stress_moments_Nm(s);
  double sum_mzz = 0, sum_gmz = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    sum_mzz += moments[i](2, 2), sum_gmz += gravity_m_s2 * s.particles.mass_kg[i] * s.particles.z[i];
  return sum_mzz / sum_gmz;
}

// A periodic layer settled under gravity: no side wall carries any weight,
// so the whole body's moments obey sum M_zz = g sum m z exactly at rest, and
// a slab's vertical stress is the weight above it per unit area.
TEST(Geostatic, ASettledPeriodicLayerCarriesItsOwnWeight) {
  const AssemblySpec spec = periodic_layer_spec();
  const SettledBody& settled = settled_periodic_layer();
  const lab::DepositionResult& r = settled.result;
  ASSERT_TRUE(r.converged) << "steps " << r.steps << " UFR " << r.unbalanced_force_ratio << " KE "
                           << r.kinetic_energy_ratio;
  const SimState& s = settled.body.state;
  const std::vector<Mat3> moments = particle_stress_moments_Nm(s);
  double sum_mzz = 0, sum_gmz = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    sum_mzz += moments[i](2, 2), sum_gmz += spec.settle.gravity_m_s2 * s.particles.mass_kg[i] * s.particles.z[i];
  note("identity: sum M_zz " + num(sum_mzz) + " N m against g sum m z " + num(sum_gmz) + " after " +
       std::to_string(r.steps) + " steps, UFR " + num(r.unbalanced_force_ratio));
  // The identity's residual is sum_i z_i times particle i's unbalanced force
  // (and the kinetic terms): at an unbalanced-force ratio of 1e-3 of the mean
  // contact force, a few mean weights deep, under 0.5% (measured 1e-4; leaving
  // out the floor's moments, the wall term, misses by 5%: measured with that mutant).
  test::expect_rel(sum_gmz, sum_mzz, 0.005, "sum of M_zz against g sum m z");

  // A slab in the middle third: its vertical stress against the weight above
  // its mid-plane. Centre-based assignment smears the slab's ends over a
  // grain: a slab 1/3 of the depth (about 4 diameters) reads within 2%
  // (measured 0.2%).
  const BulkVolumes bulk = bulk_volumes(s, spec.container);
  Rev slab;
  slab.cylinder = false;
  slab.box = {Vec3(-spec.container.size_x_m / 2, -spec.container.size_y_m / 2, bulk.surface_height_m / 3),
              Vec3(spec.container.size_x_m / 2, spec.container.size_y_m / 2, 2 * bulk.surface_height_m / 3)};
  const RevStress rs = rev_stresses({slab}, s, moments, spec.container)[0];
  const Overburden overburden(s, spec.settle.gravity_m_s2, spec.container.footprint_area_m2());
  note("slab sigma_v " + num(rs.sigma_v_Pa()) + " Pa against overburden " + num(overburden.above_Pa(slab.centre_z_m())) +
       " Pa; K0 " + num(rs.k0()) + "; porosity " + num(bulk.porosity));
  test::expect_rel(overburden.above_Pa(slab.centre_z_m()), rs.sigma_v_Pa(), 0.02, "slab sigma_v against overburden");
  EXPECT_GT(rs.k0(), 0.0);
  EXPECT_LT(rs.k0(), 1.5);
}

// The soft start: the same body settled first with softer contacts, then
// stiffened in stages, ends in equilibrium at the material's own stiffness
// with the same packing, and the soft stage ran at the longer time step that
// the critical step's 1/sqrt(NormK) gives.
TEST(Geostatic, ASoftStartEndsAtTheMaterialsStiffnessInEquilibrium) {
  test::use_one_thread();
  const SettledBody& plain = settled_periodic_layer();
  ASSERT_TRUE(plain.result.converged);
  AssemblySpec spec = periodic_layer_spec();
  // A quarter: this soft unit's stiffness number k_N / (sigma d) is only
  // about 2e3 at the tile's 10 kPa, so a hundredth would leave the rigid limit
  // that the soft start relies on (the report's material has 2e7).
  spec.settle.soft_start_stiffness = 0.25;
  Body soft = build_body(spec);
  std::vector<SettleProgress> seen;
  const lab::DepositionResult rs = settle_body(soft, spec.settle, [&](const SettleProgress& p) { seen.push_back(p); });
  ASSERT_TRUE(rs.converged) << "steps " << rs.steps << " UFR " << rs.unbalanced_force_ratio;
  // The progress reports walk the stages in order, at the stated stiffness,
  // and the last one is the result.
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().stage, 0);
  EXPECT_EQ(seen.front().stiffness_factor, 0.25);
  EXPECT_EQ(seen.back().stage, seen.back().stages);
  EXPECT_EQ(seen.back().stiffness_factor, 1.0);
  EXPECT_EQ(seen.back().steps_total, rs.steps);
  EXPECT_EQ(seen.back().stage_result.unbalanced_force_ratio, rs.unbalanced_force_ratio);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GT(seen[i].steps_total, seen[i - 1].steps_total);
    EXPECT_GE(seen[i].stage, seen[i - 1].stage);
    EXPECT_LE(seen[i].stage, seen[i - 1].stage + 1);
  }
  // The final stage is the material's: the plain body's step, to the bit.
  EXPECT_EQ(soft.time_step_s, plain.body.time_step_s);
  // Every step limit (Cundall's, the tangential spring's and dashpot's) goes
  // as sqrt(m / k): a quarter of the stiffness, twice the step.
  EXPECT_NEAR(soft.soft_start_time_step_s / soft.time_step_s, 2.0, 1e-9);
  EXPECT_GT(soft.soft_start_steps, 0u);
  // From a quarter up in factors of at most 10^(1/5): ceil(5 log10 4) = 4
  // stages, the last at the material's own.
  EXPECT_EQ(soft.soft_start_stages, 4);
  EXPECT_LT(soft.soft_start_steps, rs.steps);  // the stiffening stages ran too
  const double identity = sum_mzz_over_g_sum_mz(soft.state, spec.settle.gravity_m_s2);
  const double n_plain = bulk_volumes(plain.body.state, spec.container).porosity;
  const double n_soft = bulk_volumes(soft.state, spec.container).porosity;
  note("soft start: " + std::to_string(rs.steps) + " steps (" + std::to_string(soft.soft_start_steps) +
       " soft) against " + std::to_string(plain.result.steps) + "; porosity " + num(n_soft) + " against " +
       num(n_plain) + "; sum M_zz / g sum m z " + num(identity));
  // In equilibrium at the full stiffness: the periodic layer's identity, to
  // the same 0.5% as above (measured 0.12% with the stages damped, the
  // default; 0.2% undamped).
  EXPECT_NEAR(identity, 1.0, 0.005);
  // The same packing: 0.005 is the LAMMPS comparison's bound on porosity
  // (measured 0.0006 damped, 0.0004 undamped).
  EXPECT_NEAR(n_soft, n_plain, 0.005);
}

// The stiffening stages' local damping must be a damping factor, [0, 1)
// (its effect on the stages: tests/assembly/stiff_settle_validation_test.cpp).
TEST(Geostatic, AStiffeningDampingOfOneIsRefused) {
  AssemblySpec spec = periodic_layer_spec();
  spec.settle.soft_start_stiffness = 0.25;
  spec.settle.stiffening_local_damping = 1.0;
  Body body = build_body(spec);
  EXPECT_THROW(settle_body(body, spec.settle), std::invalid_argument);
}

// A rigid box with frictionless side walls: a wall pushes only horizontally,
// so it carries no weight and the identity of the periodic layer holds
// again; with friction the walls carry part of the weight (Janssen) and the
// body's own moments fall short of it.
TEST(Geostatic, FrictionlessSideWallsCarryNoWeightAndFrictionalOnesDo) {
  test::use_one_thread();
  const lab::Specimen& tile = small_tile();
  auto settle_in_box = [&](double wall_mu) {
    AssemblySpec spec;
    spec.container.shape = ContainerShape::kBox;
    spec.container.size_x_m = spec.container.size_y_m = 0.04;
    spec.container.height_m = 0.05;
    spec.units.push_back({"unit", small_unit(0.5), tile});
    spec.regions.push_back({"layer", {Vec3(-0.02, -0.02, 0), Vec3(0.02, 0.02, 0.05)}, 0});
    spec.settle.unbalanced_force_tolerance = 1e-3;
    spec.settle.wall_mu_sliding = wall_mu;
    Body body = build_body(spec);
    for (std::size_t i = 0; i < body.state.particles.size(); ++i)
      EXPECT_TRUE(sphere_inside(spec.container, body.state.particles.position(Index(i)), body.state.particles.radius_m[i]));
    const lab::DepositionResult r = settle_body(body, spec.settle);
    EXPECT_TRUE(r.converged) << "wall friction " << wall_mu << ": " << r.steps << " steps";
    const double identity = sum_mzz_over_g_sum_mz(body.state, spec.settle.gravity_m_s2);
    note("box, wall friction " + num(wall_mu) + ": sum M_zz / g sum m z = " + num(identity) + " after " +
         std::to_string(r.steps) + " steps");
    return identity;
  };
  // As the periodic layer's identity (0.5%, measured there 1e-4).
  EXPECT_NEAR(settle_in_box(0.0), 1.0, 0.005);
  // Janssen: walls with friction hold up part of a column 1.25 widths tall;
  // at least a few percent of the moment goes missing (measured below).
  EXPECT_LT(settle_in_box(0.5), 0.98);
}

}  // namespace
}  // namespace soilunit::assembly
