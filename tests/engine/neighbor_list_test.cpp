// Tests for engine/neighbor: the Verlet list equals brute force, and contact
// history survives rebuilds and periodic wrapping.
#include "neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "measure/measure.hpp"
#include "scenes/bed_scene.hpp"

namespace soilunit {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * (double(rng() >> 11) * 0x1.0p-53); }

SimModel one_species_model(double mu, double mu_rolling) {
  SimModel m;
  m.species = {Species{"s", 2650.0, 1e7, 0.2}};
  PairCoefficients c;
  c.mu_sliding = mu;
  c.mu_rolling = mu_rolling;
  m.pair_coefficients = {c};
  return m;
}

/// Random spheres (radii log-uniform in [r_min, r_max]) in a cell, overlaps allowed.
SimState random_spheres(std::size_t n, double r_min, double r_max, const Mat3& cell, std::array<bool, 3> periodic,
                        std::uint64_t seed) {
  SimState s;
  s.domain.cell_m = cell;
  s.domain.periodic = periodic;
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 f(uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1));
    const double r = r_min * std::pow(r_max / r_min, uniform(rng, 0, 1));
    s.particles.add(ParticleId(i), 0, cell * f, r, 2650.0, 1e7, false);
  }
  return s;
}

std::vector<std::pair<ParticleId, ParticleId>> listed_pairs(const SimState& s) {
  std::vector<std::pair<ParticleId, ParticleId>> out;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const ParticleId a = s.particles.id[s.pairs.i[k]], b = s.particles.id[s.pairs.j[k]];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct ListCase {
  const char* name;
  double size_ratio;
  std::array<bool, 3> periodic;
  bool sheared;
};

class NeighborListVsBruteForce : public ::testing::TestWithParam<ListCase> {};

TEST_P(NeighborListVsBruteForce, SamePairsAsBruteForce) {
  const ListCase c = GetParam();
  Mat3 cell = Eigen::DiagonalMatrix<double, 3>(0.04, 0.05, 0.06);
  if (c.sheared) cell(0, 2) = 0.015, cell(1, 0) = -0.01;  // a skewed parallelepiped
  const double r_max = 0.002;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SimModel model = one_species_model(0.5, 0.0);
    model.skin_m = 0.3 * r_max / c.size_ratio + 1e-4;
    Simulation sim(model, random_spheres(1500, r_max / c.size_ratio, r_max, cell, c.periodic, seed));
    const auto listed = listed_pairs(sim.state());
    // The list holds exactly the pairs whose surfaces are closer than the skin.
    const auto brute = brute_force_pairs(sim.state(), sim.model().skin_m);
    EXPECT_EQ(listed, brute) << c.name << " seed " << seed;
    // No pair is listed twice.
    EXPECT_TRUE(std::adjacent_find(listed.begin(), listed.end()) == listed.end()) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, NeighborListVsBruteForce,
    ::testing::Values(ListCase{"mono_box", 1.0, {false, false, false}, false},
                      ListCase{"ratio2_periodic", 2.0, {true, true, true}, false},
                      ListCase{"ratio10_periodic_xy", 10.0, {true, true, false}, false},
                      ListCase{"ratio10_sheared_periodic", 10.0, {true, true, true}, true}),
    [](const auto& info) { return std::string(info.param.name); });

// A periodic cell only one bin wide along some axis must still list each pair once.
TEST(NeighborList, SmallPeriodicCellHasNoDuplicates) {
  SimModel model = one_species_model(0.5, 0.0);
  model.skin_m = 1e-4;
  const Mat3 cell = Eigen::DiagonalMatrix<double, 3>(0.0085, 0.0085, 0.03);
  Simulation sim(model, random_spheres(60, 0.001, 0.002, cell, {true, true, true}, 7));
  EXPECT_EQ(listed_pairs(sim.state()), brute_force_pairs(sim.state(), sim.model().skin_m));
}

// A sphere resting on an incline is held by its tangential spring and its
// rolling spring. Both are contact history: if a rebuild lost them, the sphere
// would slip a little at every rebuild. Forcing a rebuild every step must give
// the same trajectory as rebuilding only when needed.
TEST(ContactHistory, SurvivesForcedRebuilds) {
  auto run = [](bool rebuild_every_step) {
    SimModel model = one_species_model(0.8, 0.5);
    model.pair_coefficients[0].ndamp = 0.5;
    model.pair_coefficients[0].tdamp = 0.5;
    const double slope = 0.2;  // tan(alpha) = 0.2 < mu and the sphere cannot roll (mu_r R_eff large)
    model.gravity_m_s2 = 9.81 * Vec3(std::sin(std::atan(slope)), 0, -std::cos(std::atan(slope)));
    WallSpec floor;
    floor.direction = Vec3::UnitZ();
    model.walls = {floor};
    SimState s;
    s.domain.cell_m = Eigen::DiagonalMatrix<double, 3>(1, 1, 1);
    s.domain.origin_m = Vec3(-0.5, -0.5, 0);
    s.particles.add(0, 0, Vec3(0, 0, 0.002), 0.002, 2650, model.species[0].bulk_modulus_Pa(), false);
    Simulation sim(model, s);
    for (int k = 0; k < 20000; ++k) {
      sim.step();
      if (rebuild_every_step) sim.rebuild_neighbors();
    }
    return sim.state().particles.position(0);
  };
  const Vec3 normal = run(false);
  const Vec3 forced = run(true);
  // Bit-for-bit the same arithmetic: the list of one wall contact does not
  // change order, so only lost history could make them differ.
  EXPECT_EQ(normal, forced);
  // And the sphere is held: it moves along the slope only by the elastic
  // deflection of its springs, far less than a radius (0.002 m).
  EXPECT_LT(std::abs(normal.x()), 1e-5);
}

// A rebuild carries history in one of two ways: through its permutation of
// the particles when they are those of the last rebuild, or by particle id
// (after particles were added, removed or reordered). Both must carry the
// same springs, rolling angles and bridges, with the same signs: a settling
// bed with rolling resistance and capillary bridges, run once as it comes
// (the permutation path at every rebuild) and once with the record of the
// last rebuild's particles erased before every step (the id path), must give
// the same bits.
TEST(ContactHistory, PermutationAndIdPathsCarryTheSameHistory) {
  BedSceneOptions o;
  o.particles = 1500;
  o.mu_rolling = 0.1;
  BedScene scene = make_bed_scene(o);
  scene.model.pair_coefficients[0].capillary_gamma_N_m = 0.072;
  scene.model.pair_coefficients[0].capillary_vol = 0.1;
  scene.model.pair_coefficients[0].capillary_angle_deg = 10;
  auto run = [&](bool by_id) {
    Simulation sim(scene.model, scene.state);
    if (by_id) sim.set_step_hook([](Simulation& s) { s.mutable_state().pairs.ids_at_build.clear(); });
    sim.run(3000);
    const ParticleArrays& p = sim.state().particles;
    std::vector<double> out;
    for (ParticleId id = 0; id < p.size(); ++id) {
      const Index i = p.index_of(id);
      for (const auto* c : {&p.x, &p.y, &p.z, &p.wx, &p.wy, &p.wz}) out.push_back((*c)[i]);
    }
    return std::make_pair(out, sim.state().rebuilds);
  };
  const auto [by_permutation, rebuilds] = run(false);
  const auto [by_id, rebuilds_by_id] = run(true);
  EXPECT_GT(rebuilds, 10u);  // the bed collapses: many rebuilds, with contacts to carry
  EXPECT_EQ(rebuilds, rebuilds_by_id);
  ASSERT_EQ(by_permutation.size(), by_id.size());
  EXPECT_EQ(0, std::memcmp(by_permutation.data(), by_id.data(), by_id.size() * sizeof(double)));
}

// A contact across a periodic face, loaded tangentially while both spheres
// drift through the face: the relative motion must equal that of the same
// pair in the middle of a closed box (history kept through wrapping).
TEST(ContactHistory, SurvivesPeriodicWrapping) {
  struct Outcome {
    Vec3 separation_m, relative_velocity_m_s;
    std::uint64_t rebuilds;
  };
  auto run = [](bool across_face) {
    SimModel model = one_species_model(10.0, 0.0);  // sticking: the spring carries the load
    model.pair_coefficients[0].norm_k = -50.0;     // soft: ~50 steps of contact
    model.time_step_factor = 0.1;
    SimState s;
    s.domain.cell_m = Eigen::DiagonalMatrix<double, 3>(0.05, 0.05, 0.05);
    s.domain.periodic = {across_face, true, true};
    const double r = 0.002, x0 = across_face ? 0.0498 : 0.025;
    const double k = model.species[0].bulk_modulus_Pa();
    s.particles.add(0, 0, Vec3(x0 - r, 0.025, 0.025), r, 2650, k, false);
    s.particles.add(1, 0, Vec3(x0 + r, 0.025, 0.025), r, 2650, k, false);
    // They approach at 0.02 m/s and slide at 0.02 m/s; across the face both
    // also drift at 1 m/s through it (Galilean invariance: same relative motion),
    // while the reference pair barely moves and is never rebuilt.
    const double drift = across_face ? 1.0 : 0.0;
    s.particles.set_velocity(0, Vec3(drift + 0.01, 0.01, 0));
    s.particles.set_velocity(1, Vec3(drift - 0.01, -0.01, 0));
    Simulation sim(model, s);
    sim.run(40);  // still in contact (duration pi sqrt(m_eff/k) ~ 48 steps)
    const ParticleArrays& p = sim.state().particles;
    const Index a = p.index_of(0), b = p.index_of(1);
    Vec3 d = p.position(b) - p.position(a);
    d.x() -= 0.05 * std::nearbyint(d.x() / 0.05);
    return Outcome{d, p.velocity(b) - p.velocity(a), sim.state().rebuilds};
  };
  const Outcome reference = run(false);
  const Outcome wrapped = run(true);
  EXPECT_EQ(reference.rebuilds, 1u);  // only the initial build
  EXPECT_GT(wrapped.rebuilds, 3u);    // several rebuilds (and wraps) during the contact
  // Same physics; positions differ only by the round-off of different
  // coordinates (~0.05 m, double precision ~1e-17 relative): 1e-12 m is far
  // below the 1e-5 m overlap and the tangential deflection.
  EXPECT_NEAR((wrapped.separation_m - reference.separation_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR((wrapped.relative_velocity_m_s - reference.relative_velocity_m_s).norm(), 0.0, 1e-9);
  // The tangential spring did act: the sliding velocity (-0.02 m/s) changed.
  EXPECT_GT(std::abs(reference.relative_velocity_m_s.y() + 0.02), 0.002);
}

}  // namespace
}  // namespace soilunit
