// Tests for scenes/bed_scene: the tiled bed (`bench bed --tile`) is the
// settled bed repeated in the periodic plane, so every copy of a sphere feels
// the force of the original.
#include "scenes/bed_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "measure/measure.hpp"

namespace soilunit {
namespace {

/// A small bed collapsed for a while: many contacts, spheres across the
/// periodic faces, non-zero velocities and spins.
SimState collapsed_bed(const BedScene& scene) {
  Simulation sim(scene.model, scene.state);
  sim.run(3000);
  return std::move(sim).take_state();
}

TEST(BedScene, TiledBedRepeatsTheBedInThePeriodicPlane) {
  BedSceneOptions o;
  o.particles = 1000;
  o.mu_rolling = 0.1;
  const BedScene scene = make_bed_scene(o);
  const SimState bed = collapsed_bed(scene);
  constexpr int kTiles = 3;
  const SimState tiled = tile_bed(bed, scene.model, scene.box_side_m, kTiles);
  const std::size_t n = bed.particles.size();
  ASSERT_EQ(tiled.particles.size(), n * kTiles * kTiles);
  EXPECT_DOUBLE_EQ(tiled.domain.cell_m(0, 0), kTiles * scene.box_side_m);
  EXPECT_DOUBLE_EQ(tiled.domain.cell_m(1, 1), kTiles * scene.box_side_m);
  EXPECT_EQ(tiled.pairs.size(), 0u);  // history restarts at zero

  // Forces before any step, with no history on either side: the tiled bed is
  // a periodic repeat of the bed, so each copy has the contacts of its
  // original. Only the rounding of the shifted coordinates differs (about
  // 1e-17 m at 0.3 m, times k_N ~ 1e5 N/m: ~1e-12 N against a weight of
  // 1.7e-3 N), hence the tolerance of 1e-9 N.
  const Simulation one(scene.model, tile_bed(bed, scene.model, scene.box_side_m, 1));
  const Simulation many(scene.model, tiled);
  const ParticleArrays& p1 = one.state().particles;
  const ParticleArrays& pk = many.state().particles;
  double largest_force_N = 0;
  for (std::size_t copy = 0; copy < std::size_t(kTiles * kTiles); ++copy)
    for (std::size_t id = 0; id < n; id += 7) {
      const Index a = p1.index_of(ParticleId(id));
      const Index b = pk.index_of(ParticleId(copy * n + id));
      EXPECT_NEAR(pk.fx[b], p1.fx[a], 1e-9) << "copy " << copy << " id " << id;
      EXPECT_NEAR(pk.fy[b], p1.fy[a], 1e-9) << "copy " << copy << " id " << id;
      EXPECT_NEAR(pk.fz[b], p1.fz[a], 1e-9) << "copy " << copy << " id " << id;
      EXPECT_EQ(pk.vz[b], p1.vz[a]);
      EXPECT_EQ(pk.wx[b], p1.wx[a]);
      EXPECT_EQ(pk.z[b], p1.z[a]);
      largest_force_N = std::max(largest_force_N, std::abs(p1.fz[a]));
    }
  EXPECT_GT(largest_force_N, 1e-3);  // the bed is in contact: the comparison means something
  EXPECT_NEAR(coordination_number(many.state()), coordination_number(one.state()), 1e-12);
  for (std::size_t i = 0; i < pk.size(); ++i) {
    ASSERT_GE(pk.x[i], 0.0);
    ASSERT_LT(pk.x[i], kTiles * scene.box_side_m);
  }
}

TEST(BedScene, TileCountBelowOneIsRefused) {
  const BedScene scene = make_bed_scene(BedSceneOptions{});
  EXPECT_THROW(tile_bed(scene.state, scene.model, scene.box_side_m, 0), InputError);
}

}  // namespace
}  // namespace soilunit
