#include "lab/deposition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/stopwatch.hpp"
#include "lab/specimen.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {

std::vector<WallSpec> cylinder_container_walls(const CylinderContainer& container, std::uint16_t species) {
  WallSpec floor;
  floor.name = "floor";
  floor.shape = WallShape::kPlane;
  floor.direction = Vec3::UnitZ();
  floor.species = species;
  WallSpec vessel;
  vessel.name = "vessel";
  vessel.shape = WallShape::kCylinder;
  vessel.direction = Vec3::UnitZ();
  vessel.radius_m = container.radius_m;
  vessel.inside = true;
  vessel.species = species;
  return {floor, vessel};
}

double grain_froude_squared(const SimModel& model, const SimState& s) {
  const double g = model.gravity_m_s2.norm();
  const ParticleArrays& p = s.particles;
  double reference = 0;
  for (std::size_t i = 0; i < p.size(); ++i) reference += p.mass_kg[i] * g * 2 * p.radius_m[i];
  return reference > 0 ? 2 * kinetic_energy(s).translational_J / reference : 0.0;
}

DepositionResult deposit_under_gravity(Simulation& sim, const DepositionSettings& c, const DepositionObserver& observe) {
  const auto start = std::chrono::steady_clock::now();
  SimState& s = sim.mutable_state();
  s.record_pair_forces = true;
  // No test before the highest sphere could have landed: a gas at rest has
  // no kinetic energy and no contact force, and would pass both criteria.
  double top = 0;
  for (double z : s.particles.z) top = std::max(top, z);
  const double fall_s = std::sqrt(2 * top / c.gravity_m_s2);
  DepositionResult out;
  bool moved = false;
  for (std::uint64_t done = 0; done < c.max_steps;) {
    const std::uint64_t chunk = std::min(c.check_every_steps, c.max_steps - done);
    sim.run(chunk);
    done += chunk;
    out.steps = done;
    if (c.check_at_once) {
      // At rest from the start: nothing to wait for.
    } else if (c.wait_for_motion) {
      out.kinetic_energy_ratio = grain_froude_squared(sim.model().spec, s);
      moved = moved || out.kinetic_energy_ratio > 10 * c.kinetic_energy_tolerance;
      if (!moved) continue;
    } else if (s.time_s < fall_s) {
      continue;
    }
    const StressReport r = average_stress(s, 1.0);  // only the mean contact force is read
    out.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), s, r.mean_contact_force_N);
    out.kinetic_energy_ratio = grain_froude_squared(sim.model().spec, s);
    out.converged = r.mean_contact_force_N > 0 && out.unbalanced_force_ratio <= c.unbalanced_force_tolerance &&
                    out.kinetic_energy_ratio <= c.kinetic_energy_tolerance;
    if (observe) {
      out.wall_s = seconds_since(start);
      observe(out);
    }
    if (out.converged) break;
  }
  out.wall_s = seconds_since(start);
  return out;
}

double specimen_height_m(const SimState& s) {
  const ParticleArrays& p = s.particles;
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius_m[i]);
  return top;
}

namespace {

double mean_diameter_m(const SimState& s) {
  double sum = 0;
  for (double r : s.particles.radius_m) sum += 2 * r;
  return s.particles.size() ? sum / double(s.particles.size()) : 0.0;
}

}  // namespace

double sphere_volume_in_slab_m3(double z, double r, double a, double b) {
  const double lo = std::clamp(a - z, -r, r), hi = std::clamp(b - z, -r, r);
  auto integral = [r](double u) { return kPi * (r * r * u - u * u * u / 3); };  // of pi (r^2 - u^2) du
  return hi > lo ? integral(hi) - integral(lo) : 0.0;
}

double surface_height_m(const SimState& s, const Footprint& f) {
  const ParticleArrays& p = s.particles;
  const double d = mean_diameter_m(s);
  if (p.size() == 0 || !(d > 0)) return 0.0;
  const int cells_x = std::max(1, int(std::ceil(2 * f.half_x_m / (2 * d))));
  const int cells_y = std::max(1, int(std::ceil(2 * f.half_y_m / (2 * d))));
  const double size_x = 2 * f.half_x_m / cells_x, size_y = 2 * f.half_y_m / cells_y;
  std::vector<double> top(std::size_t(cells_x) * cells_y, -1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int a = std::clamp(int((p.x[i] + f.half_x_m) / size_x), 0, cells_x - 1);
    const int b = std::clamp(int((p.y[i] + f.half_y_m) / size_y), 0, cells_y - 1);
    double& t = top[std::size_t(a) * cells_y + b];
    t = std::max(t, p.z[i] + p.radius_m[i]);
  }
  double sum = 0;
  int used = 0;
  for (int a = 0; a < cells_x; ++a)
    for (int b = 0; b < cells_y; ++b) {
      const double cx = -f.half_x_m + (a + 0.5) * size_x, cy = -f.half_y_m + (b + 0.5) * size_y;
      const double t = top[std::size_t(a) * cells_y + b];
      if (t < 0) continue;
      if (f.walled && f.round && std::hypot(cx, cy) > f.half_x_m - d) continue;
      if (f.walled && !f.round && (std::abs(cx) > f.half_x_m - d || std::abs(cy) > f.half_y_m - d)) continue;
      sum += t, ++used;
    }
  return used ? sum / used : specimen_height_m(s);
}

double surface_height_m(const SimState& s, double radius_m) {
  return surface_height_m(s, Footprint{radius_m, radius_m, true, true});
}

CylinderVoidRatio cylinder_void_ratio(const SimState& s, double radius_m) {
  CylinderVoidRatio out;
  const double solid = solid_volume_m3(s);
  const double area = kPi * radius_m * radius_m;
  out.surface_height_m = surface_height_m(s, radius_m);
  out.bulk = (area * out.surface_height_m - solid) / solid;
  const double d = mean_diameter_m(s);
  const double a = 2 * d, b = out.surface_height_m - 2 * d;
  if (b <= a) {
    out.core = out.bulk;  // too shallow for a core: the bulk value is all there is
    return out;
  }
  double inside = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    inside += sphere_volume_in_slab_m3(s.particles.z[i], s.particles.radius_m[i], a, b);
  out.core = (area * (b - a) - inside) / inside;
  return out;
}

}  // namespace soilunit::lab
