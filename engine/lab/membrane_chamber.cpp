#include "lab/membrane_chamber.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {
namespace {

using clock = std::chrono::steady_clock;

/// A copy of particles `keep` (in that order) with ids 0.., at rest.
SimState select_particles(const SimState& from, const std::vector<Index>& keep, const Vec3& shift_m) {
  SimState to;
  const ParticleArrays& p = from.particles;
  ParticleId next = 0;
  for (Index i : keep) {
    const double r = p.radius_m[i];
    const double density = p.mass_kg[i] / (4.0 / 3.0 * kPi * r * r * r);
    to.particles.add(next++, p.species[i], p.position(i) + shift_m, r, density, p.bulk_radius_N_m[i] / r, p.fixed[i]);
  }
  return to;
}

std::vector<Index> in_id_order(const ParticleArrays& p, std::vector<Index> keep) {
  std::sort(keep.begin(), keep.end(), [&](Index a, Index b) { return p.id[a] < p.id[b]; });
  return keep;
}

/// One step of the stiffness-scaled servo of walls.hpp on a wall's spring
/// force: the speed towards the grains, capped.
double servo_speed(const WallState& w, double target_N, double dt_s, double cap_m_s) {
  const double error_N = target_N - w.elastic_compressive_force_N;
  const double speed = w.contact_stiffness_N_m > 0 ? 0.1 * error_N / (w.contact_stiffness_N_m * dt_s)
                                                   : (error_N > 0 ? cap_m_s : -cap_m_s);
  return std::clamp(speed, -cap_m_s, cap_m_s);
}

/// The mapping's last step: the specimen squeezed to `pressure` by a rigid
/// cylinder and two plates, servo-held on all three (the rigid mould the
/// report packs in and then removes). A carved specimen's rough outer layer,
/// whose spheres' centres reach only the cut radius, settles against the
/// cylinder here, so the membrane later meets a smooth specimen and the cell
/// pressure strains it by the consolidation's fraction of a percent. Returns
/// the cylinder's final radius.
double fit_into_cylinder(Simulation& sim, double pressure_Pa, double rate_1_s, const MembraneTriaxialSettings& c,
                         CompressionResult& record) {
  SimState& st = sim.mutable_state();
  const double dt = sim.dt_s();
  enum { kFloor, kLid, kMould };
  // Fast while far from the target (the outer layer is loose), quasi-static near it.
  sim.set_step_hook([&, dt](Simulation& sm) {
    SimState& x = sm.mutable_state();
    const double radius = x.walls[kMould].radius_m;
    const double height = x.walls[kLid].point_m.z() - x.walls[kFloor].point_m.z();
    const double near = std::abs(x.walls[kMould].elastic_compressive_force_N /
                                     (pressure_Pa * 2 * kPi * radius * height) - 1) < 0.2 ? 1.0 : 10.0;
    x.walls[kLid].velocity_m_s =
        Vec3(0, 0, -servo_speed(x.walls[kLid], pressure_Pa * kPi * radius * radius, dt, near * rate_1_s * height));
    x.walls[kMould].radial_velocity_m_s =
        -servo_speed(x.walls[kMould], pressure_Pa * 2 * kPi * radius * height, dt, near * rate_1_s * radius);
  });
  for (std::uint64_t done = 0; done < c.max_consolidation_steps;) {
    const std::uint64_t chunk = std::min(c.check_every_steps, c.max_consolidation_steps - done);
    sim.run(chunk);
    done += chunk;
    record.steps = done;
    const double radius = st.walls[kMould].radius_m;
    const double height = st.walls[kLid].point_m.z() - st.walls[kFloor].point_m.z();
    const double sigma_z = st.walls[kLid].compressive_force_N / (kPi * radius * radius);
    const double sigma_r = st.walls[kMould].compressive_force_N / (2 * kPi * radius * height);
    record.stress_Pa = Vec3(sigma_r, sigma_r, sigma_z).asDiagonal();
    record.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), st, average_stress(st, 1.0).mean_contact_force_N);
    if (std::abs(sigma_z / pressure_Pa - 1) <= c.stress_tolerance &&
        std::abs(sigma_r / pressure_Pa - 1) <= c.stress_tolerance &&
        record.unbalanced_force_ratio <= c.unbalanced_force_tolerance) {
      record.converged = true;
      break;
    }
  }
  sim.set_step_hook(nullptr);
  return st.walls[kMould].radius_m;
}

}  // namespace

/// A non-periodic box around the chamber with room for the barrel.
void fit_domain(SimState& s, double reach_m, double z_low_m, double z_high_m) {
  s.domain = Domain();
  s.domain.origin_m = Vec3(-reach_m, -reach_m, z_low_m);
  s.domain.cell_m = Vec3(2 * reach_m, 2 * reach_m, z_high_m - z_low_m).asDiagonal();
}

WallSpec plate(const char* name, double z_m, const Vec3& normal) {
  WallSpec w;
  w.name = name;
  w.shape = WallShape::kPlane;
  w.point_m = Vec3(0, 0, z_m);
  w.direction = normal;
  w.species = 0;
  return w;
}

SimState carve_cylinder(const SimState& periodic, double height_to_diameter, double& radius_m) {
  const Domain& d = periodic.domain;
  const Mat3& cell = d.cell_m;
  if (!d.any_periodic() || std::abs(cell(0, 1)) + std::abs(cell(0, 2)) + std::abs(cell(1, 2)) + std::abs(cell(1, 0)) +
                                   std::abs(cell(2, 0)) + std::abs(cell(2, 1)) >
                               1e-12 * cell.norm())
    throw InputError("", "/specimen", "carving a cylinder needs a periodic specimen in an axis-aligned cell");
  const ParticleArrays& p = periodic.particles;
  double r_max = 0;
  for (double r : p.radius_m) r_max = std::max(r_max, r);
  // Spheres whose centres lie in the cut (a random packing's number density
  // is right for centres), the cut one largest radius inside the cell so
  // that no sphere crosses the cell's faces.
  const double diameter = std::min({cell(0, 0), cell(1, 1), cell(2, 2) / height_to_diameter});
  const double cut_radius = 0.5 * diameter - r_max;
  const double cut_height = height_to_diameter * diameter - 2 * r_max;
  const Vec3 axis = d.origin_m + 0.5 * Vec3(cell(0, 0), cell(1, 1), 0);
  const double z0 = d.origin_m.z() + 0.5 * (cell(2, 2) - cut_height);
  std::vector<Index> keep;
  std::vector<Vec3> wrapped(p.size());
  double z_low = 1e300;
  radius_m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 s = d.fractional(p.position(Index(i)));
    for (int a = 0; a < 3; ++a) s[a] -= std::floor(s[a]);
    wrapped[i] = d.origin_m + cell * s;
    const Vec3& x = wrapped[i];
    const double rho = std::hypot(x.x() - axis.x(), x.y() - axis.y());
    if (rho <= cut_radius && x.z() >= z0 && x.z() <= z0 + cut_height) {
      keep.push_back(Index(i));
      z_low = std::min(z_low, x.z() - p.radius_m[i]);
      radius_m = std::max(radius_m, rho + p.radius_m[i]);  // the membrane touches the outermost sphere
    }
  }
  if (keep.size() < 10)
    throw InputError("", "/specimen", "the carved cylinder holds " + std::to_string(keep.size()) +
                                          " spheres; the periodic specimen is too small for a membrane test");
  SimState moved = periodic;
  for (std::size_t i = 0; i < p.size(); ++i) moved.particles.set_position(Index(i), wrapped[i]);
  return select_particles(moved, in_id_order(p, keep), Vec3(-axis.x(), -axis.y(), -z_low));
}

ChamberedSpecimen chamber_specimen(const SimModel& base, const SimState& specimen, double container_radius_m,
                                   double sigma3, const MembraneTriaxialSettings& c, MembraneTriaxialTest& t) {
  double radius = container_radius_m;
  SimState s;
  if (specimen.domain.any_periodic()) {
    s = carve_cylinder(specimen, c.height_to_diameter, radius);
  } else {
    std::vector<Index> all(specimen.particles.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = Index(i);
    double z_low = 1e300;
    for (std::size_t i = 0; i < all.size(); ++i) z_low = std::min(z_low, specimen.particles.z[i] - specimen.particles.radius_m[i]);
    s = select_particles(specimen, in_id_order(specimen.particles, all), Vec3(0, 0, -z_low));
  }
  if (!(radius > 0)) throw InputError(base.source, "/specimen", "the specimen's cylinder radius is unknown");
  SimModel grains_model = base;
  grains_model.gravity_m_s2 = Vec3::Zero();
  const GrainScale scale = grain_scale(grains_model, s);
  {
    double z_top = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) z_top = std::max(z_top, s.particles.z[i] + s.particles.radius_m[i]);
    WallSpec mould;
    mould.name = "mould";
    mould.shape = WallShape::kCylinder;
    mould.direction = Vec3::UnitZ();
    mould.radius_m = radius;
    mould.inside = true;
    grains_model.walls = {plate("bottom_plate", 0.0, Vec3::UnitZ()), plate("top_plate", z_top, -Vec3::UnitZ()), mould};
    fit_domain(s, 2 * radius, -0.5 * z_top, 1.5 * z_top);
    s.record_pair_forces = true;
    Simulation fit(std::move(grains_model), std::move(s));
    // The mould's target: the specimen's own mean stress (its packing
    // pressure, less what the cut released), at most the confinement.
    const double p_own = average_stress(fit.state(), kPi * radius * radius * z_top).stress_Pa.trace() / 3.0;
    t.mould_pressure_Pa = std::clamp(p_own, 0.05 * sigma3, sigma3);
    const auto mould_start = clock::now();
    radius = fit_into_cylinder(fit, t.mould_pressure_Pa,
                               strain_rate_for_inertial_number(c.consolidation_inertial_number, scale, t.mould_pressure_Pa),
                               c, t.mould);
    t.mould.wall_s = seconds_since(mould_start);
    s = std::move(fit).take_state();
    // Plates at the specimen's lowest and highest points again.
    double z_low = 1e300;
    for (std::size_t i = 0; i < s.particles.size(); ++i) z_low = std::min(z_low, s.particles.z[i] - s.particles.radius_m[i]);
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.z[i] -= z_low;
    s.wall_contacts = WallContacts();
    s.walls.clear();
  }
  return {std::move(s), radius, scale};
}

}  // namespace soilunit::lab
