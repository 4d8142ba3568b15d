// Gravity deposition and the direct shear box: the ring geometry against
// closed forms, the servoed plate that slides, the void-ratio measures, the
// Mohr–Coulomb fit, and small deposition and shear runs checked for static
// equilibrium, confinement and the quasi-static balance of the two halves.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/walls.hpp"
#include "lab/deposition.hpp"
#include "lab/direct_shear.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"
#include "measure/measure.hpp"
#include "step/simulation.hpp"

namespace soilunit {
namespace {

WallSpec test_ring(bool with_flange) {
  WallSpec w;
  w.shape = WallShape::kRing;
  w.direction = Vec3::UnitZ();
  w.radius_m = 0.01;
  w.ring = {0.0, 0.02, with_flange ? 0.015 : 0.0, true};
  return w;
}

WallState state_of(const WallSpec& w) {
  WallState s;
  s.point_m = w.point_m;
  s.radius_m = w.radius_m;
  return s;
}

// Exact geometry (1e-12 m: rounding only).
TEST(RingWall, GapIsTheDistanceToTheNearestPointOfShellOrFlange) {
  const WallSpec ring = test_ring(true);
  const WallState st = state_of(ring);
  const double r = 0.001;
  // Inside, within the extent: the shell at the same height.
  WallGap g = wall_gap(ring, st, Vec3(0.008, 0, 0.01), r);
  EXPECT_NEAR(g.gap_m, 0.01 - 0.008 - r, 1e-12);
  EXPECT_NEAR(g.normal.x(), -1, 1e-12);
  // Below the ring, inside its radius: the rim at the bottom (no flange there).
  g = wall_gap(ring, st, Vec3(0.0095, 0, -0.0003), r);
  EXPECT_NEAR(g.gap_m, std::hypot(0.0005, 0.0003) - r, 1e-12);
  // Above the flange (in the plane of axial_max), between its radii: straight down.
  g = wall_gap(ring, st, Vec3(0, 0.012, 0.0208), r);
  EXPECT_NEAR(g.gap_m, 0.0008 - r, 1e-12);
  EXPECT_NEAR(g.normal.z(), 1, 1e-12);
  // Beyond the flange's outer edge: the edge.
  g = wall_gap(ring, st, Vec3(0.0156, 0, 0.0204), r);
  EXPECT_NEAR(g.gap_m, std::hypot(0.0006, 0.0004) - r, 1e-12);
  // Without a flange the same point sees the shell's top rim.
  const WallSpec bare = test_ring(false);
  g = wall_gap(bare, state_of(bare), Vec3(0, 0.012, 0.0208), r);
  EXPECT_NEAR(g.gap_m, std::hypot(0.002, 0.0008) - r, 1e-12);
}

TEST(RingWall, ModelRefusesAnEmptyExtentAndAServo) {
  SimModel m;
  m.source = "box.json";
  m.species = {Species{}};
  m.pair_coefficients = {PairCoefficients{}};
  WallSpec w = test_ring(false);
  w.ring.axial_max_m = w.ring.axial_min_m;
  m.walls = {w};
  EXPECT_THROW(Simulation(m, SimState()), InputError);
  w = test_ring(false);
  w.servo.enabled = true;
  m.walls = {w};
  EXPECT_THROW(Simulation(m, SimState()), InputError);
}

// The direct-shear top plate slides with the upper ring while its servo
// steers only the normal component.
TEST(PlaneServo, KeepsThePrescribedTangentialVelocity) {
  WallSpec plate;
  plate.direction = -Vec3::UnitZ();
  plate.velocity_m_s = Vec3(0.02, 0, 0);
  plate.servo.enabled = true;
  plate.servo.target_pressure_Pa = 1e5;
  plate.servo.area_m2 = 1e-3;
  plate.servo.gain_m_per_s_Pa = 1e-7;
  plate.servo.max_speed_m_s = 1.0;
  WallState s = state_of(plate);
  s.compressive_force_N = 50;  // 50 kPa of the 100 kPa asked
  advance_wall(plate, s, 1e-3);
  EXPECT_DOUBLE_EQ(s.velocity_m_s.x(), 0.02);
  EXPECT_NEAR(s.velocity_m_s.z(), -1e-7 * 5e4, 1e-15);  // towards the particles, gain x error
  EXPECT_NEAR(s.point_m.x(), 0.02e-3, 1e-15);
}

// One sphere between the floor and a servoed plate, no gravity: at rest both
// springs carry the target force F, so the plate stands at 2R - 2 F / k_N
// (absolute k_N via NormK < 0). Checked to 0.1% of the overlap F / k_N.
TEST(PlaneServo, StiffnessScaledLawSettlesOnTheSpringForce) {
  SimModel m;
  m.source = "servo";
  m.species = {Species{}};
  PairCoefficients c;
  c.norm_k = -1e5;  // k_N = 1e5 N/m
  c.ndamp = 0.7;
  c.shear_k = 0.9;
  m.pair_coefficients = {c};
  const double radius = 0.0025, force = 1.0, area = 1e-4;
  WallSpec floor;
  floor.direction = Vec3::UnitZ();
  WallSpec plate;
  plate.point_m = Vec3(0, 0, 2 * radius + 1e-4);  // 0.1 mm above the sphere: the approach runs at the cap
  plate.direction = -Vec3::UnitZ();
  plate.servo.enabled = true;
  plate.servo.target_pressure_Pa = force / area;
  plate.servo.area_m2 = area;
  plate.servo.stiffness_fraction = 0.1;
  plate.servo.max_speed_m_s = 0.01;
  m.walls = {floor, plate};
  SimState s;
  s.domain.origin_m = Vec3(-0.01, -0.01, -0.001);
  s.domain.cell_m = Vec3(0.02, 0.02, 0.01).asDiagonal();
  s.particles.add(0, 0, Vec3(0, 0, radius), radius, 2650, 1e8, false);
  Simulation sim(m, s);
  sim.run(20000);
  const double overlap = force / 1e5;
  EXPECT_NEAR(sim.state().walls[1].point_m.z(), 2 * radius - 2 * overlap, 1e-3 * overlap);
  EXPECT_NEAR(sim.state().walls[1].elastic_compressive_force_N, force, 1e-3 * force);
}

TEST(MohrCoulombFit, RecoversALineAndTheSecantOfOnePoint) {
  const double tan_phi = std::tan(30.0 * kPi / 180);
  const lab::MohrCoulombFit f = lab::fit_mohr_coulomb({50e3, 100e3, 150e3}, {2e3 + 50e3 * tan_phi, 2e3 + 100e3 * tan_phi,
                                                                            2e3 + 150e3 * tan_phi});
  EXPECT_NEAR(f.phi_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.cohesion_Pa, 2e3, 1e-6);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(lab::fit_mohr_coulomb({100e3}, {100e3}).phi_deg, 45.0, 1e-12);
}

// A column of n touching spheres of diameter d in a cylinder of radius R = d:
// the core slab [2d, (n-2)d] holds exactly n-4 sphere volumes, so
// e_core = (pi R^2 (n-4) d) / ((n-4) pi d^3 / 6) - 1 = 6 R^2 / d^2 - 1 = 5.
TEST(CylinderVoidRatio, CoreSlabCutsSpheresExactly) {
  const double d = 0.002, radius = d;
  const int n = 10;
  SimState s;
  for (int k = 0; k < n; ++k) s.particles.add(ParticleId(k), 0, Vec3(0, 0, d / 2 + k * d), d / 2, 2650, 1e8, false);
  const lab::CylinderVoidRatio e = lab::cylinder_void_ratio(s, radius);
  EXPECT_NEAR(e.surface_height_m, n * d, 1e-15);
  EXPECT_NEAR(e.core, 5.0, 1e-12);
  EXPECT_NEAR(e.bulk, 6.0 * radius * radius * n * d / (n * d * d * d) - 1, 1e-12);
}

constexpr const char* kSmallBox = R"({
  "specimen": {"particles": 250, "seed": 2, "initial_solid_fraction": 0.3,
    "grains": [{"name": "a", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
  "packing": {"method": "gravity_cylinder", "container": {"radius_m": 0.015, "height_m": 0.04},
    "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "direct_shear": {"normal_stress_Pa": [40000], "max_displacement_m": 0.002,
    "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}}
})";

const lab::PackResult& small_box_specimen() {
  static const lab::PackResult r = lab::pack_specimen(lab::parse_lab_config(kSmallBox, "small_box.json"));
  return r;
}

// At rest the floor and the vessel wall (by friction, Janssen) together
// carry the weight: the vertical wall forces sum to m g within 1%, the
// stop rule's unbalanced-force tolerance (0.5%) with room for rounding.
TEST(GravityDeposition, SettlesToRestWithTheWeightOnTheWalls) {
  const lab::PackResult& r = small_box_specimen();
  ASSERT_TRUE(r.deposition.converged);
  EXPECT_LE(r.deposition.unbalanced_force_ratio, 0.005);
  EXPECT_LE(r.deposition.kinetic_energy_ratio, 1e-6);
  const lab::LabConfig config = lab::parse_lab_config(kSmallBox, "small_box.json");
  SimModel model = config.model_for(config.packing);
  model.gravity_m_s2 = Vec3(0, 0, -9.81);
  model.walls = lab::cylinder_container_walls(config.container, 0);
  Simulation sim(model, r.specimen.state);  // recomputes the wall forces of the saved state
  double weight = 0;
  for (double m : sim.state().particles.mass_kg) weight += m * 9.81;
  const double carried = -(sim.state().walls[0].force_N.z() + sim.state().walls[1].force_N.z());
  EXPECT_NEAR(carried / weight, 1.0, 0.01);
  // A settled random packing in a narrow vessel: looser than random close
  // packing (e 0.57) and denser than the gas it came from (e 2.33).
  EXPECT_GT(r.void_ratio, 0.57);
  EXPECT_LT(r.void_ratio, 1.2);
}

TEST(DirectShear, HalvesBalanceAndTheBoxHoldsEverySphere) {
  const lab::LabConfig config = lab::parse_lab_config(kSmallBox, "small_box.json");
  const lab::DirectShearTest t = lab::run_direct_shear(config, small_box_specimen().specimen, 40e3);
  ASSERT_TRUE(t.loading_converged);
  ASSERT_GT(t.curve.size(), 100u);
  EXPECT_NEAR(t.split_height_m, 0.5 * t.specimen_height_m, 1e-15);
  // Quasi-static: what the upper half receives the lower half passes to its
  // walls. Compared over the second half of the travel, where the shear
  // force is fully mobilised, averaged to damp the grain-scale rattle.
  double upper = 0, lower = 0, normal = 0;
  int n = 0;
  for (const lab::ShearPoint& p : t.curve)
    if (p.displacement_m > 0.5 * t.max_displacement_m) upper += p.shear_stress_Pa, lower += p.shear_stress_lower_Pa,
                                                        normal += p.normal_stress_Pa, ++n;
  EXPECT_NEAR(lower / upper, 1.0, 0.02);
  // The plate servo holds the normal stress on average within 2%.
  EXPECT_NEAR(normal / n / 40e3, 1.0, 0.02);
  EXPECT_GT(t.tau_max_Pa, 0);
  EXPECT_GE(t.tau_max_Pa, t.tau_p95_Pa);
  EXPECT_EQ(t.escaped_spheres, 0u);
}

// Love–Weber closed form for one bridge at contact: suction = F_max l / (3 V),
// F_max = 2 pi GAMMA cos(theta) R_harm (Eqn 2.4.7.10); exact to rounding.
TEST(CapillarySuction, OneBridgeAtContactGivesTheLoveWeberClosedForm) {
  SimModel m;
  m.source = "capillary";
  m.species = {Species{"steel", 7833.4, 2e11, 0.28}};
  PairCoefficients c;
  c.norm_k = 0.01;
  c.capillary_gamma_N_m = 0.072, c.capillary_vol = 0.5, c.capillary_angle_deg = 20;
  m.pair_coefficients = {c};
  SimState s;
  s.domain.origin_m = Vec3::Constant(-0.01);
  s.domain.cell_m = Mat3::Identity() * 0.02;
  const double r = 0.001, l = 2 * r - 1e-6;  // touching
  s.particles.add(0, 0, Vec3(0, 0, 0), r, 7833.4, m.species[0].bulk_modulus_Pa(), false);
  s.particles.add(1, 0, Vec3(l, 0, 0), r, 7833.4, m.species[0].bulk_modulus_Pa(), false);
  const Simulation sim(m, s);  // the first force stage forms the bridge
  const double volume = 1e-6;
  const double f_max = 2 * kPi * 0.072 * std::cos(20 * kPi / 180) * r;  // R_harm = r
  EXPECT_NEAR(capillary_suction_Pa(sim.model(), sim.state(), volume) / (f_max * l / (3 * volume)), 1.0, 1e-12);
  // Dry: no bridge, no suction.
  m.pair_coefficients[0].capillary_gamma_N_m = 0;
  const Simulation dry(m, s);
  EXPECT_EQ(capillary_suction_Pa(dry.model(), dry.state(), volume), 0.0);
}

// With Table 3.2.6.1's bridges (GAMMA 0.072 N/m, VOL 0.5, theta 20 deg) on
// the test stage the box carries a suction, and by Bishop an apparent
// cohesion > 0; the dry box none. Order of magnitude: bridges on the Z
// contacts per sphere at solid fraction phi give Z phi F_max / (pi d^2);
// a factor 3 either way allows for bridge-only pairs (more), stretched
// bridges (weaker) and the box's looser wall layer.
TEST(DirectShear, CapillaryBridgesAddSuctionAndTheDryBoxHasNone) {
  const lab::LabConfig dry = lab::parse_lab_config(kSmallBox, "small_box.json");
  std::string wet_text = kSmallBox;
  const std::string test_pairs = R"("pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}}
})";
  wet_text.replace(wet_text.rfind(test_pairs), test_pairs.size(),
                   R"("pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3,
                       "GAMMA_N_m": 0.072, "VOL": 0.5, "ANG_deg": 20}}
})");
  const lab::LabConfig wet = lab::parse_lab_config(wet_text, "small_box_wet.json");
  const lab::DirectShearTest w = lab::run_direct_shear(wet, small_box_specimen().specimen, 40e3);
  const lab::DirectShearTest d = lab::run_direct_shear(dry, small_box_specimen().specimen, 40e3);
  EXPECT_EQ(d.capillary_suction_Pa, 0.0);
  ASSERT_GT(w.capillary_suction_Pa, 0.0);
  const double r = 0.0025, f_max = 2 * kPi * 0.072 * std::cos(20 * kPi / 180) * r;
  const lab::ShearPoint& end = w.curve.back();
  const double estimate = end.coordination * (1 / (1 + end.void_ratio)) * f_max / (kPi * 4 * r * r);
  EXPECT_GT(w.capillary_suction_Pa, estimate / 3);
  EXPECT_LT(w.capillary_suction_Pa, estimate * 3);
}

TEST(DirectShear, RefusesASpecimenFromAnotherContainer) {
  lab::LabConfig config = lab::parse_lab_config(kSmallBox, "small_box.json");
  config.container.radius_m = 0.02;
  EXPECT_THROW(lab::run_direct_shear(config, small_box_specimen().specimen, 40e3), InputError);
}

TEST(LabConfigShear, NamesTheKeyOfAMisplacedOrUnknownSetting) {
  const std::string base = kSmallBox;
  auto message = [](const std::string& text) {
    try {
      lab::parse_lab_config(text, "bad.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string bad = base;
  bad.replace(bad.find("\"gravity_cylinder\""), 18, "\"funnel\"");
  EXPECT_NE(message(bad).find("/packing/method"), std::string::npos) << message(bad);
  bad = base;
  bad.replace(bad.find("\"container\""), 11, "\"pressure_Pa\": 1000, \"container\"");
  EXPECT_NE(message(bad).find("/packing/pressure_Pa"), std::string::npos) << message(bad);
  // A periodic-cell triaxial cannot test a deposited specimen (the membrane one can).
  bad = base;
  bad.replace(bad.find("\"direct_shear\": {\"normal_stress_Pa\": [40000], \"max_displacement_m\": 0.002,"), 74,
              "\"triaxial\": {\"confining_Pa\": [40000],");
  EXPECT_NE(message(bad).find("isotropic_periodic"), std::string::npos) << message(bad);
  bad.replace(bad.find("\"triaxial\": {"), 13, "\"triaxial\": {\"apparatus\": \"membrane\",");
  EXPECT_EQ(message(bad), "no error");
}

}  // namespace
}  // namespace soilunit
