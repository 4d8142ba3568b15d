#include "scenes/bed_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/error.hpp"
#include "measure/measure.hpp"

namespace soilunit {
namespace {

/// Uniform in [lo, hi) from 53 random bits: the same numbers on every platform
/// (std::uniform_real_distribution is implementation-defined).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng() >> 11) * 0x1.0p-53);
}

}  // namespace

BedScene make_bed_scene(const BedSceneOptions& o) {
  const double radius = 0.0025, density = 2650.0;
  BedScene scene;
  SimModel& m = scene.model;
  m.source = "bench bed";
  m.species = {Species{"glass", density, 1.724e8, 0.17}};
  PairCoefficients c;
  c.norm_k = 1.0;
  c.shear_k = 0.9;
  c.ndamp = 0.69;
  c.tdamp = 0.0;
  c.mu_sliding = 0.5;
  c.mu_rolling = o.mu_rolling;
  m.pair_coefficients = {c};
  m.law.clamp_normal_force = o.clamp_normal_force;
  m.gravity_m_s2 = Vec3(0, 0, -9.81);
  m.time_step_s = o.time_step_s;
  m.skin_m = 0.5 * radius;  // the peers' 1.25 mm

  const double side = 0.1 * std::sqrt(double(o.particles) / 20000.0);
  const int nx = static_cast<int>(std::lround(side / (0.1 / 18)));
  const double a = side / nx;
  const double jitter = 0.0002, z0 = 0.003;
  const std::size_t per_layer = std::size_t(nx) * nx;
  const std::size_t layers = (o.particles + per_layer - 1) / per_layer;
  const double z_top = z0 + double(layers - 1) * a;
  scene.box_side_m = side;

  SimState& s = scene.state;
  s.domain.origin_m = Vec3(0, 0, 0);
  s.domain.cell_m = Eigen::DiagonalMatrix<double, 3>(side, side, z_top + 0.05);
  s.domain.periodic = {true, true, false};
  WallSpec floor;
  floor.name = "floor";
  floor.shape = WallShape::kPlane;
  floor.point_m = Vec3::Zero();
  floor.direction = Vec3::UnitZ();
  m.walls = {floor};

  std::mt19937_64 rng(o.seed);
  const double bulk = m.species[0].bulk_modulus_Pa();
  std::size_t id = 0;
  for (std::size_t k = 0; k < layers && id < o.particles; ++k)
    for (int jy = 0; jy < nx && id < o.particles; ++jy)
      for (int ix = 0; ix < nx && id < o.particles; ++ix) {
        const double x = (ix + 0.5) * a + uniform(rng, -jitter, jitter);
        const double y = (jy + 0.5) * a + uniform(rng, -jitter, jitter);
        const double z = z0 + double(k) * a + uniform(rng, -jitter, jitter);
        s.particles.add(ParticleId(id), 0, Vec3(x, y, z), radius, density, bulk, false);
        const Vec3 v(uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05));
        s.particles.set_velocity(Index(id), v);
        ++id;
      }
  return scene;
}

BedMeasurement measure_bed(const SimState& s, double side) {
  const ParticleArrays& p = s.particles;
  const int columns = std::max(1, static_cast<int>(std::lround(side / 0.01)));
  std::vector<double> top(std::size_t(columns) * columns, 0.0);
  double solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto column = [&](double c) {
      double f = c / side;
      f -= std::floor(f);
      return std::min(columns - 1, static_cast<int>(f * columns));
    };
    const std::size_t cell = std::size_t(column(p.y[i])) * columns + column(p.x[i]);
    top[cell] = std::max(top[cell], p.z[i] + p.radius_m[i]);
    solid += 4.0 / 3.0 * kPi * std::pow(p.radius_m[i], 3);
  }
  double h = 0;
  for (double t : top) h += t;
  h /= double(top.size());
  const double lo = 0.03, hi = h - 0.03;
  double slab_solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] > lo && p.z[i] < hi) slab_solid += 4.0 / 3.0 * kPi * std::pow(p.radius_m[i], 3);
  BedMeasurement out;
  out.surface_height_m = h;
  out.porosity_bulk = hi > lo ? 1.0 - slab_solid / (side * side * (hi - lo)) : 0.0;
  out.porosity_bed = 1.0 - solid / (side * side * h);
  out.coordination = coordination_number(s);
  return out;
}

SimState tile_bed(const SimState& bed, const SimModel& model, double side, int tiles) {
  if (tiles < 1) throw InputError("", "tiles", "tile_bed: " + std::to_string(tiles) + " is not allowed (1 or more)");
  const ParticleArrays& p = bed.particles;
  SimState s;
  s.domain = bed.domain;
  s.domain.cell_m(0, 0) = side * tiles;
  s.domain.cell_m(1, 1) = side * tiles;
  auto wrap = [side](double c) { return c - side * std::floor(c / side); };
  ParticleId id = 0;
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx)
      for (std::size_t i = 0; i < p.size(); ++i, ++id) {
        const Vec3 at(wrap(p.x[i]) + side * tx, wrap(p.y[i]) + side * ty, p.z[i]);
        const double r = p.radius_m[i];
        const Species& sp = model.species[p.species[i]];
        s.particles.add(id, p.species[i], at, r, sp.density_kg_m3, sp.bulk_modulus_Pa(), p.fixed[i] != 0);
        const Index k = Index(s.particles.size() - 1);
        s.particles.set_velocity(k, p.velocity(Index(i)));
        s.particles.set_angular_velocity(k, p.angular_velocity(Index(i)));
      }
  s.time_s = bed.time_s;
  return s;
}

}  // namespace soilunit
