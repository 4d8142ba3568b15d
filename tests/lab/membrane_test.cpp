// The bonded-sphere membrane and the membrane triaxial test: bonds and
// pressure faces against closed forms, the sleeve's geometry and volume, the
// carving of a cylinder out of a periodic specimen, and a small membrane test
// checked for its stress path, its integrity and its determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "forces/bond_forces.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"
#include "lab/membrane.hpp"
#include "lab/membrane_triaxial.hpp"
#include "step/simulation.hpp"

namespace soilunit {
namespace {

// Closed form: f = -(k (L - L0) + c dL/dt) n, c = 2 zeta sqrt(m_eff k); 1e-12 relative is rounding.
TEST(Bond, ForceIsTheSpringAndDashpotAlongTheLine) {
  const Bond bond{0, 1, 0.002, 1000.0, 0.5, false};
  const Vec3 xa(0, 0, 0), xb(0.0025, 0, 0);
  Vec3 f = bond_force_on_b(bond, xa, xb, Vec3::Zero(), Vec3::Zero(), 1.0, 1.0);
  EXPECT_NEAR(f.x(), -1000.0 * 0.0005, 1e-12);  // stretched: b pulled back to a
  f = bond_force_on_b(bond, xa, Vec3(0.0015, 0, 0), Vec3::Zero(), Vec3::Zero(), 1.0, 1.0);
  EXPECT_NEAR(f.x(), 1000.0 * 0.0005, 1e-12);  // compressed: pushed away
  // At the rest length, separating at 0.1 m/s: the dashpot alone, m_eff = 0.5 kg.
  f = bond_force_on_b(bond, xa, Vec3(0.002, 0, 0), Vec3::Zero(), Vec3(0.1, 0, 0), 1.0, 1.0);
  EXPECT_NEAR(f.x(), -2 * 0.5 * std::sqrt(0.5 * 1000.0) * 0.1, 1e-12);
  // Tension only: compressed, no force at all.
  const Bond slack{0, 1, 0.002, 1000.0, 0.5, true};
  f = bond_force_on_b(slack, xa, Vec3(0.0015, 0, 0), Vec3::Zero(), Vec3(-0.1, 0, 0), 1.0, 1.0);
  EXPECT_EQ(f.norm(), 0.0);
}

SimModel one_species_model() {
  SimModel m;
  m.source = "membrane_test";
  m.species = {Species{"s", 1000.0, 1e7, 0.3}};
  m.pair_coefficients = {PairCoefficients{}};
  return m;
}

SimState empty_box(double half_width_m) {
  SimState s;
  s.domain.origin_m = Vec3::Constant(-half_width_m);
  s.domain.cell_m = Mat3::Identity() * 2 * half_width_m;
  return s;
}

// Two free spheres on one undamped bond oscillate with T = 2 pi sqrt(m_eff / k).
// The bond is stiffer than the contacts, so it sets the automatic dt: the
// default factor 0.2 times 0.2 pi sqrt(m / k), 35 steps per period, where
// velocity Verlet shortens the period by (omega dt)^2 / 24 = 1.3e-3; 3e-3
// allows for that and for reading the period off sampled crossings.
TEST(Bond, BondedPairOscillatesAtItsNaturalPeriod) {
  SimModel m = one_species_model();
  const double r = 0.001, k = 2e4, rest = 0.004;
  m.bonds = {Bond{0, 1, rest, k, 0.0, false}};
  SimState s = empty_box(0.02);
  s.particles.add(0, 0, Vec3(-0.5 * rest - 0.0001, 0, 0), r, 1000.0, 1e7, false);
  s.particles.add(1, 0, Vec3(0.5 * rest + 0.0001, 0, 0), r, 1000.0, 1e7, false);
  Simulation sim(m, s);
  const double mass = 1000.0 * 4.0 / 3.0 * kPi * r * r * r;
  const double period = 2 * kPi * std::sqrt(0.5 * mass / k);
  EXPECT_NEAR(sim.dt_s() / (0.2 * 0.2 * kPi * std::sqrt(mass / k)), 1.0, 1e-12);
  // Times at which the separation passes its rest length going inwards.
  std::vector<double> crossings;
  double previous = 0.0002;
  while (crossings.size() < 6) {
    sim.step();
    const ParticleArrays& p = sim.state().particles;
    const double stretch = std::abs(p.x[0] - p.x[1]) - rest;
    if (previous > 0 && stretch <= 0) crossings.push_back(sim.state().time_s);
    previous = stretch;
  }
  const double measured = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  EXPECT_NEAR(measured / period, 1.0, 3e-3);
}

TEST(Bond, BadBondsAreRejectedNamingTheBond) {
  SimModel m = one_species_model();
  SimState s = empty_box(0.02);
  s.particles.add(0, 0, Vec3(0, 0, 0), 0.001, 1000.0, 1e7, false);
  s.particles.add(1, 0, Vec3(0.003, 0, 0), 0.001, 1000.0, 1e7, false);
  m.bonds = {Bond{0, 7, 0.003, 100.0, 0.0, false}};
  try {
    Simulation sim(m, s);
    FAIL() << "a bond to a missing particle was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/bonds/0"), std::string::npos) << e.what();
  }
  m.bonds = {Bond{0, 1, 0.0, 100.0, 0.0, false}};
  EXPECT_THROW({ Simulation sim(m, s); }, InputError);
  m.bonds = {Bond{0, 1, 0.003, 100.0, 0.0, false}};
  EXPECT_NO_THROW({ Simulation sim(m, s); });
  s.domain.periodic = {true, true, true};  // no periodic images for bonds
  EXPECT_THROW({ Simulation sim(m, s); }, InputError);
}

struct Sleeve {
  SimModel model = one_species_model();
  SimState state = empty_box(0.05);
  lab::MembraneLayout layout;
};

Sleeve make_sleeve(double inner_radius_m, double height_m) {
  Sleeve v;
  lab::MembraneSpec spec;  // Table 3.3.2.1: r = 0.85 mm
  v.layout = lab::build_membrane(spec, 0, inner_radius_m, 0.0, height_m, 0, v.model, v.state);
  refresh_id_map(v.state);
  return v;
}

TEST(Membrane, SleeveIsAHexagonalNetThatStartsUnstressedAndUntouched) {
  const Sleeve v = make_sleeve(0.02, 0.04);
  const ParticleArrays& p = v.state.particles;
  const double r = 0.85e-3;
  const std::size_t rows = v.layout.rings.size(), around = v.layout.rings.front().size();
  EXPECT_EQ(p.size(), rows * around);
  // Around: the most spheres whose chords are at least 2r.
  const double rc = 0.02 + r;
  EXPECT_GE(2 * rc * std::sin(kPi / double(around)), 2 * r);
  EXPECT_LT(2 * rc * std::sin(kPi / double(around + 1)), 2 * r);
  EXPECT_EQ(v.model.pressure_faces.size(), 2 * around * (rows - 1));
  EXPECT_EQ(v.model.bonds.size(), around * rows + 2 * around * (rows - 1));
  std::map<ParticleId, int> bonds_of;
  for (const Bond& b : v.model.bonds) {
    ++bonds_of[b.a], ++bonds_of[b.b];
    EXPECT_GE(b.rest_length_m, 2 * r * (1 - 1e-12));  // no two bonded spheres overlap
    EXPECT_LT(b.rest_length_m, 2.2 * r);              // and they are neighbours
  }
  for (std::size_t k = 0; k < rows; ++k)
    for (ParticleId id : v.layout.rings[k]) {
      EXPECT_EQ(bonds_of[id], k == 0 || k == rows - 1 ? 4 : 6);
      EXPECT_EQ(p.fixed[v.state.ids.index_of_id[id]], k == 0 || k == rows - 1 ? 1 : 0);  // clamped ends
    }
  double closest = 1e300;  // brute force over all pairs
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) closest = std::min(closest, (p.position(Index(i)) - p.position(Index(j))).norm());
  EXPECT_GE(closest, 2 * r * (1 - 1e-12));
}

// Volume: between the inscribed polygon's prism and the cylinder through the
// centres (the band of chords lies between them), exactly quadratic under a
// radial stretch (the flux formula is homogeneous of degree 2 in x, y), and
// the inner volume of a right sleeve within 0.1% of pi (R_c - r)^2 H (the
// polygon's deficit, (2 pi / n)^2 / 6 = 0.02% at n = 153 here).
TEST(Membrane, VolumeOfTheSleeveAgainstClosedForms) {
  Sleeve v = make_sleeve(0.02, 0.04);
  const double rc = 0.02 + 0.85e-3;
  const double n = double(v.layout.rings.front().size());
  const lab::MembraneGeometry g = lab::membrane_geometry(v.state, v.layout);
  const double cylinder = kPi * rc * rc * g.height_m;
  EXPECT_NEAR(g.height_m, 0.04, 1e-12);
  EXPECT_LE(g.centre_volume_m3, cylinder);
  EXPECT_GE(g.centre_volume_m3, 0.5 * n * rc * rc * std::sin(2 * kPi / n) * g.height_m);
  EXPECT_NEAR(g.inner_volume_m3 / (kPi * 0.02 * 0.02 * 0.04), 1.0, 1e-3);
  ParticleArrays& p = v.state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] *= 1.1, p.y[i] *= 1.1;
  EXPECT_NEAR(lab::membrane_geometry(v.state, v.layout).centre_volume_m3 / g.centre_volume_m3, 1.21, 1e-12);
}

// Pressure faces: on a closed band with flat ends the loads cancel (net force
// 0 to rounding), and their radial sum is p times the band's area projected
// on the radial directions (closed form for the chord band: within 0.1%).
TEST(Membrane, CellPressureLoadsTheSleeveInwardsOnItsArea) {
  Sleeve v = make_sleeve(0.02, 0.04);
  v.model.time_step_s = 1e-7;
  v.state.face_pressure_Pa = 70e3;
  Simulation sim(v.model, v.state);
  const ParticleArrays& p = sim.state().particles;
  Vec3 net = Vec3::Zero();
  double inward = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 f(p.fx[i], p.fy[i], p.fz[i]);
    net += f;
    inward -= f.x() * p.x[i] / std::hypot(p.x[i], p.y[i]) + f.y() * p.y[i] / std::hypot(p.x[i], p.y[i]);
  }
  const double rc = 0.02 + 0.85e-3;
  const double side = 70e3 * 2 * kPi * rc * 0.04;
  EXPECT_LT(net.norm(), 1e-9 * side);
  EXPECT_NEAR(inward / side, 1.0, 1e-3);
}

TEST(Membrane, CarvedCylinderKeepsTheCentresInsideTheCut) {
  lab::SpecimenSpec spec;
  spec.particles = 800;
  spec.cell_aspect = 2.0;
  spec.grains = {lab::GrainClass{Species{"g", 2650, 1.724e8, 0.17}, 0.0025, 1.0}};
  const SimState gas = lab::make_random_gas(spec);
  const double width = gas.domain.cell_m(0, 0);
  EXPECT_NEAR(gas.domain.cell_m(2, 2) / width, 2.0, 1e-12);
  double radius = 0;
  const SimState cut = lab::carve_cylinder(gas, 2.0, radius);
  const ParticleArrays& p = cut.particles;
  double low = 1e300, outer = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.id[i], ParticleId(i));  // renumbered in id order
    const double rho = std::hypot(p.x[i], p.y[i]);
    EXPECT_LE(rho, 0.5 * width - 0.0025 + 1e-12);
    outer = std::max(outer, rho + p.radius_m[i]);
    low = std::min(low, p.z[i] - p.radius_m[i]);
  }
  EXPECT_NEAR(low, 0.0, 1e-15);
  EXPECT_EQ(radius, outer);
  EXPECT_FALSE(cut.domain.any_periodic());
  // The gas is uniform: the cut holds its share of the centres (binomial
  // sigma ~ sqrt(N) = 14 at N ~ 200; 25% is about 3.5 sigma).
  const double cut_r = 0.5 * width - 0.0025, cut_h = 2 * width - 0.005;
  const double expected = 800.0 * kPi * cut_r * cut_r * cut_h / (2 * width * width * width);
  EXPECT_NEAR(double(p.size()) / expected, 1.0, 0.25);
}

const char* kSmallMembraneConfig = R"({
  "specimen": {"particles": 600, "seed": 3, "cell_aspect": 2.0,
    "grains": [{"name": "g", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
  "packing": {"pressure_Pa": 10000,
    "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"apparatus": "membrane", "membrane": {"sphere_radius_m": 0.00125},
    "confining_Pa": [70000], "inertial_number": 2e-3, "max_axial_strain": 0.01,
    "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
})";

struct SmallRun {
  lab::TriaxialTest test;
};

const SmallRun& small_run() {
  static const SmallRun run = [] {
    const lab::LabConfig config = lab::parse_lab_config(kSmallMembraneConfig, "small_membrane");
    const lab::PackResult packed = lab::pack_specimen(config);
    return SmallRun{lab::run_triaxial(config, packed.specimen, 70e3)};
  }();
  return run;
}

// Consolidation reaches the confinement on the plate (1%, the settings'
// tolerance) at rest; the specimen's axial balance holds (bottom vs top plate
// 10%: the membrane's friction on the grains is the only other axial path);
// and every grain stays inside the sleeve.
TEST(MembraneTriaxial, ConsolidatesToTheCellPressureAndKeepsItsGrains) {
  const lab::TriaxialTest& t = small_run().test;
  ASSERT_TRUE(t.membrane);
  const lab::MembraneTriaxialTest& m = *t.membrane;
  EXPECT_TRUE(t.consolidation.converged);
  EXPECT_TRUE(m.mould.converged);
  EXPECT_NEAR(t.consolidation.stress_Pa(2, 2) / 70e3, 1.0, 0.01);
  EXPECT_LE(t.consolidation.unbalanced_force_ratio, 0.005);
  EXPECT_LT(m.max_plate_force_mismatch, 0.10);
  EXPECT_GT(m.specimen_spheres, 200u);
  EXPECT_GT(m.membrane_spheres, m.specimen_spheres);
  // Grains inside the sleeve: centre radius below the local ring radius.
  const SimState& s = m.final_state;
  const std::uint16_t membrane = 1;  // after the one grain species
  double sleeve_min = 1e300;
  for (const lab::RingProfile& r : m.profile_final) sleeve_min = std::min(sleeve_min, r.radius_m);
  double grain_max = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (s.particles.species[i] != membrane)
      grain_max = std::max(grain_max, std::hypot(s.particles.x[i], s.particles.y[i]));
  EXPECT_LT(grain_max, sleeve_min + 0.00125);
  // The curve starts at the consolidated state, where the sleeve is slack:
  // the lateral-stress measurement, calibrated there, reads the cell
  // pressure, and its raw ratio is within 5% of 1 (the membrane spheres at
  // the lips' edges, as in CellPressureIsCarriedByTheGrains).
  ASSERT_GE(t.run.curve.size(), 5u);
  EXPECT_NEAR(t.run.curve.front().sigma_lateral_Pa / 70e3, 1.0, 1e-12);
  EXPECT_NEAR(m.slack_lateral_ratio, 1.0, 0.05);
  EXPECT_GT(t.run.curve.back().q_Pa, 0.0);
  EXPECT_GT(t.void_ratio0, 0.3);
  EXPECT_LT(t.void_ratio0, 1.2);
}

// The cell pressure reaches the grains: at the end of consolidation the
// membrane–grain contacts press the grains inwards with p times the sleeve's
// area between the plates' lips (2 r high each, where the membrane may rest
// on the lip instead). 8% allows for the rings at the lips' edges (one ring
// spacing of 2.2 mm in 55 mm: 4%) and for the sleeve's radius vs the grains'
// contact radius. A sleeve that carried hoop compression, or a pressure
// applied the wrong way, fails by far more.
TEST(MembraneTriaxial, CellPressureIsCarriedByTheGrains) {
  const lab::MembraneTriaxialTest& m = *small_run().test.membrane;
  const SimState& s = m.consolidated_state;
  const std::uint16_t membrane = 1;
  const PairContacts& pc = s.pairs;
  const ParticleArrays& p = s.particles;
  double inward = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] != 1) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const bool i_membrane = p.species[i] == membrane, j_membrane = p.species[j] == membrane;
    if (i_membrane == j_membrane) continue;
    const Index grain = i_membrane ? j : i;
    const Vec3 on_j = pc.load[k].force();
    const Vec3 on_grain = i_membrane ? on_j : Vec3(-on_j);
    const double rho = std::hypot(p.x[grain], p.y[grain]);
    inward -= (on_grain.x() * p.x[grain] + on_grain.y() * p.y[grain]) / rho;
  }
  double mean_radius = 0, count = 0;
  const double height = m.specimen_height_m;
  for (const lab::RingProfile& r : m.profile_consolidated)
    if (r.z_m > 0 && r.z_m < height) mean_radius += r.radius_m, ++count;
  mean_radius /= count;
  const double lips = 2 * 2 * 0.00125;
  EXPECT_NEAR(inward / (70e3 * 2 * kPi * mean_radius * (height - lips)), 1.0, 0.08);
}

// Same curve on one and on two threads: bonds and faces are summed serially
// in list order, the pairs as everywhere (forces.hpp).
TEST(MembraneTriaxial, SameNumbersOnOneAndTwoThreads) {
  const lab::TriaxialTest& two = small_run().test;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const lab::LabConfig config = lab::parse_lab_config(kSmallMembraneConfig, "small_membrane");
  const lab::PackResult packed = lab::pack_specimen(config);
  const lab::TriaxialTest one = lab::run_triaxial(config, packed.specimen, 70e3);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.run.curve.size(), two.run.curve.size());
  for (std::size_t k = 0; k < one.run.curve.size(); ++k) {
    EXPECT_EQ(one.run.curve[k].q_Pa, two.run.curve[k].q_Pa) << k;
    EXPECT_EQ(one.run.curve[k].volumetric_strain, two.run.curve[k].volumetric_strain) << k;
  }
}

TEST(MembraneTriaxial, ConfigErrorsNameTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      lab::parse_lab_config(text, "cfg.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string text = kSmallMembraneConfig;
  std::string bad = text;
  bad.replace(bad.find("\"membrane\", \"membrane\""), 22, "\"barrel\", \"membrane\"");
  EXPECT_NE(error_of(bad).find("/triaxial/apparatus"), std::string::npos) << error_of(bad);
  bad = text;
  bad.replace(bad.find("\"apparatus\": \"membrane\""), 23, "\"apparatus\": \"periodic_cell\"");
  EXPECT_NE(error_of(bad).find("/triaxial/membrane"), std::string::npos) << error_of(bad);
  bad = text;
  bad.replace(bad.find("\"sphere_radius_m\": 0.00125"), 26, "\"sphere_radius_m\": -1");
  EXPECT_NE(error_of(bad).find("/triaxial/membrane/sphere_radius_m"), std::string::npos) << error_of(bad);
}

}  // namespace
}  // namespace soilunit
