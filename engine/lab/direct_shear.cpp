#include "lab/direct_shear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {
namespace {

using clock = std::chrono::steady_clock;

double largest_radius_m(const SimState& s) {
  double r = 0;
  for (double x : s.particles.radius_m) r = std::max(r, x);
  return r;
}

WallSpec top_plate(double z_m, double area_m2, double target_Pa, double max_speed_m_s, std::uint16_t species) {
  WallSpec plate;
  plate.name = "top_plate";
  plate.shape = WallShape::kPlane;
  plate.point_m = Vec3(0, 0, z_m);
  plate.direction = -Vec3::UnitZ();
  plate.species = species;
  plate.servo.enabled = true;
  plate.servo.target_pressure_Pa = target_Pa;
  plate.servo.area_m2 = area_m2;
  // Stiffness-scaled (walls.hpp): 0.1 of the way to the target force per
  // step through the plate's own contact springs; the specimen below them is
  // softer, so the loop settles in tens of steps without overshoot.
  plate.servo.stiffness_fraction = 0.1;
  plate.servo.max_speed_m_s = max_speed_m_s;
  return plate;
}

WallSpec ring(const char* name, double radius_m, double axial_min_m, double axial_max_m, double flange_outer_m,
              bool flange_at_max, std::uint16_t species) {
  WallSpec w;
  w.name = name;
  w.shape = WallShape::kRing;
  w.direction = Vec3::UnitZ();
  w.radius_m = radius_m;
  w.ring = {axial_min_m, axial_max_m, flange_outer_m, flange_at_max};
  w.species = species;
  return w;
}

/// A non-periodic box around the shear box, its flanges and the travel.
void fit_domain(SimState& s, double reach_m, double top_m, double margin_m) {
  s.domain.periodic = {false, false, false};
  s.domain.origin_m = Vec3(-reach_m - margin_m, -reach_m - margin_m, -margin_m);
  s.domain.cell_m = Vec3(2 * (reach_m + margin_m), 2 * (reach_m + margin_m), top_m + 2 * margin_m).asDiagonal();
  s.domain.velocity_gradient_1_s = Mat3::Zero();
}

double mean_contact_force_N(const SimState& s) { return average_stress(s, 1.0).mean_contact_force_N; }

/// The walls of the split box, in the order of the shearing model.
enum ShearBoxWall { kFloor, kLower, kUpper, kPlate };

/// The specimen at rest with no contact history, as read from its file
/// (which keeps positions only), so a test run in the packing's process
/// starts from the same state as one run from the file; and in id order (the
/// file's): the neighbor sort keeps the order of spheres that share a cell,
/// so the sums, and the chaotic run, would otherwise depend on the packing's
/// last permutation.
void reset_to_file_state(SimState& state) {
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    state.particles.set_velocity(Index(i), Vec3::Zero());
    state.particles.set_angular_velocity(Index(i), Vec3::Zero());
  }
  state.pairs = PairContacts();
  state.wall_contacts = WallContacts();
  std::vector<Index> by_id(state.particles.size());
  for (std::size_t i = 0; i < by_id.size(); ++i) by_id[i] = Index(i);
  std::sort(by_id.begin(), by_id.end(), [&](Index a, Index b) { return state.particles.id[a] < state.particles.id[b]; });
  state.particles.permute(by_id);
}

/// What both stages know of the box.
struct BoxGeometry {
  double radius_m, area_m2;
  double largest_sphere_m;  ///< the specimen's largest radius
  double flange_m;          ///< the rings' flange width
  std::uint16_t wall_species;
};

struct LoadedSpecimen {
  SimState state;
  double plate_speed_m_s;  ///< the loading servo's speed limit, kept by the shearing plate
};

/// Stage 1: normal loading in the unsplit box, the plate servoed to the
/// normal stress until it holds and the specimen is at rest.
LoadedSpecimen load_normally(const SimModel& base, SimState state, const CylinderContainer& box, double gravity_m_s2,
                             const DirectShearSettings& c, const BoxGeometry& g, DirectShearTest& t) {
  const double radius = g.radius_m, area = g.area_m2, r_max = g.largest_sphere_m, flange = g.flange_m;
  const std::uint16_t wall_species = g.wall_species;
  const auto loading_start = clock::now();
  const double height0 = specimen_height_m(state);
  SimModel loading = base;
  loading.gravity_m_s2 = Vec3(0, 0, -gravity_m_s2);
  loading.walls = cylinder_container_walls(box, wall_species);
  const GrainScale scale = grain_scale(loading, state);
  const double plate_speed = strain_rate_for_inertial_number(c.loading_inertial_number, scale, c.normal_stress_Pa) * height0;
  // The plate starts on the highest sphere: it loads at once, with no approach.
  loading.walls.push_back(top_plate(height0, area, c.normal_stress_Pa, plate_speed, wall_species));
  fit_domain(state, radius + flange, 1.5 * height0, 4 * r_max);
  Simulation load(std::move(loading), std::move(state));
  load.mutable_state().record_pair_forces = true;
  t.time_step_s = load.dt_s();
  const std::size_t plate_index = 2;
  for (std::uint64_t done = 0; done < c.max_loading_steps;) {
    const std::uint64_t chunk = std::min(c.check_every_steps, c.max_loading_steps - done);
    load.run(chunk);
    done += chunk;
    t.loading_steps = done;
    const SimState& s = load.state();
    const double sigma = s.walls[plate_index].compressive_force_N / area;
    const double ufr = unbalanced_force_ratio(load.model(), s, mean_contact_force_N(s));
    if (std::abs(sigma / c.normal_stress_Pa - 1) <= c.stress_tolerance && ufr <= c.unbalanced_force_tolerance) {
      t.loading_converged = true;
      break;
    }
  }
  t.loading_wall_s = seconds_since(loading_start);
  t.specimen_height_m = load.state().walls[plate_index].point_m.z();
  t.split_height_m = 0.5 * t.specimen_height_m;
  return {std::move(load).take_state(), plate_speed};
}

/// Stage 2: the box split at mid-height, the upper ring and the plate slid at
/// constant speed, the curve recorded. Returns the final state.
SimState shear_split_box(const SimModel& base, LoadedSpecimen specimen, const CylinderContainer& box,
                         double gravity_m_s2, const DirectShearSettings& c, const BoxGeometry& g,
                         DirectShearTest& t) {
  const double radius = g.radius_m, area = g.area_m2, r_max = g.largest_sphere_m, flange = g.flange_m;
  const std::uint16_t wall_species = g.wall_species;
  const double plate_speed = specimen.plate_speed_m_s;
  SimState& loaded = specimen.state;
  const auto shear_start = clock::now();
  const double top = t.specimen_height_m;
  SimModel shear = base;
  shear.gravity_m_s2 = Vec3(0, 0, -gravity_m_s2);
  const GrainScale scale = grain_scale(shear, loaded);
  t.shear_speed_m_s = c.shear_speed_m_s > 0
                          ? c.shear_speed_m_s
                          : 10 * c.inertial_number * std::sqrt(c.normal_stress_Pa / scale.mean_density_kg_m3);
  const Vec3 v(t.shear_speed_m_s, 0, 0);
  WallSpec floor = cylinder_container_walls(box, wall_species)[0];
  const double half_gap = 0.5 * c.gap_m;
  WallSpec lower =
      ring("lower_ring", radius, -4 * r_max, t.split_height_m - half_gap, radius + flange, true, wall_species);
  WallSpec upper = ring("upper_ring", radius, t.split_height_m + half_gap, 2 * top, radius + flange, false, wall_species);
  upper.velocity_m_s = v;
  WallSpec plate = top_plate(top, area, c.normal_stress_Pa, plate_speed, wall_species);
  plate.velocity_m_s = v;  // the servo keeps this tangential part
  shear.walls = {floor, lower, upper, plate};
  fit_domain(loaded, radius + flange, 1.5 * top, 4 * r_max);
  loaded.wall_contacts = WallContacts();
  Simulation sim(std::move(shear), std::move(loaded));
  SimState& s = sim.mutable_state();
  s.record_pair_forces = true;
  const double solid = solid_volume_m3(s);
  auto measure = [&](double displacement) {
    ShearPoint pt;
    pt.displacement_m = displacement;
    pt.shear_stress_Pa = -(s.walls[kUpper].force_N.x() + s.walls[kPlate].force_N.x()) / area;
    pt.shear_stress_lower_Pa = (s.walls[kLower].force_N.x() + s.walls[kFloor].force_N.x()) / area;
    pt.normal_stress_Pa = s.walls[kPlate].compressive_force_N / area;
    pt.vertical_displacement_m = s.walls[kPlate].point_m.z() - top;
    pt.void_ratio = (area * s.walls[kPlate].point_m.z() - solid) / solid;
    pt.coordination = coordination_number(s);
    pt.kinetic_energy_ratio = grain_froude_squared(sim.model().spec, s);
    pt.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), s, mean_contact_force_N(s));
    pt.capillary_suction_Pa = capillary_suction_Pa(sim.model(), s, area * s.walls[kPlate].point_m.z());
    return pt;
  };
  t.curve.push_back(measure(0));
  t.void_ratio0 = t.curve.front().void_ratio;
  const double step_m = t.shear_speed_m_s * sim.dt_s();
  const double record = c.record_every_m > 0 ? c.record_every_m : t.max_displacement_m / 200;
  const std::uint64_t total = std::uint64_t(std::ceil(t.max_displacement_m / step_m));
  const std::uint64_t every = std::max<std::uint64_t>(1, std::uint64_t(std::llround(record / step_m)));
  for (std::uint64_t done = 0; done < total;) {
    const std::uint64_t chunk = std::min(every, total - done);
    sim.run(chunk);
    done += chunk;
    t.curve.push_back(measure(double(done) * step_m));
  }
  t.shear_steps = total;
  t.shear_wall_s = seconds_since(shear_start);
  return std::move(sim).take_state();
}

/// Integrity: the centres no longer inside the box, i.e. within the
/// footprint of neither ring (a sphere in the crescent between them, by the
/// split, is inside one), below the floor or above the plate.
std::size_t escaped_spheres(const SimState& s, double radius) {
  std::size_t escaped = 0;
  const double travel = s.walls[kUpper].point_m.x();
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double x = s.particles.x[i], y = s.particles.y[i], z = s.particles.z[i];
    const bool in_a_ring = std::hypot(x, y) <= radius || std::hypot(x - travel, y) <= radius;
    if (!in_a_ring || z < 0 || z > s.walls[kPlate].point_m.z()) ++escaped;
  }
  return escaped;
}

/// The peak, 95th-percentile and final shear stresses and the mean suction
/// of the recorded curve (its first point is before shearing).
void summarise_curve(DirectShearTest& t) {
  std::vector<double> tau;
  for (std::size_t k = 1; k < t.curve.size(); ++k) tau.push_back(t.curve[k].shear_stress_Pa);
  for (std::size_t k = 1; k < t.curve.size(); ++k) t.capillary_suction_Pa += t.curve[k].capillary_suction_Pa;
  if (t.curve.size() > 1) t.capillary_suction_Pa /= double(t.curve.size() - 1);
  for (std::size_t k = 1; k < t.curve.size(); ++k)
    if (t.curve[k].shear_stress_Pa > t.tau_max_Pa)
      t.tau_max_Pa = t.curve[k].shear_stress_Pa, t.displacement_at_max_m = t.curve[k].displacement_m;
  if (!tau.empty()) {
    std::vector<double> sorted = tau;
    std::sort(sorted.begin(), sorted.end());
    t.tau_p95_Pa = sorted[std::size_t(std::floor(0.95 * double(sorted.size() - 1)))];
    const std::size_t tail = std::max<std::size_t>(1, tau.size() / 10);
    double sum = 0;
    for (std::size_t k = tau.size() - tail; k < tau.size(); ++k) sum += tau[k];
    t.tau_final_Pa = sum / double(tail);
  }
}

}  // namespace

DirectShearTest run_direct_shear(const SimModel& base, SimState state, const CylinderContainer& box,
                                 double gravity_m_s2, const DirectShearSettings& c) {
  if (state.domain.any_periodic())
    throw InputError(base.source, "/specimen",
                     "the direct shear test needs a specimen deposited in a cylinder (packing method "
                     "\"gravity_cylinder\"), not a periodic one");
  DirectShearTest t;
  t.normal_stress_Pa = c.normal_stress_Pa;
  BoxGeometry g;
  g.radius_m = box.radius_m;
  g.area_m2 = kPi * g.radius_m * g.radius_m;
  g.largest_sphere_m = largest_radius_m(state);
  reset_to_file_state(state);
  t.max_displacement_m = c.max_displacement_m > 0 ? c.max_displacement_m : 0.2 * g.radius_m;
  g.flange_m = c.flange_width_m > 0 ? c.flange_width_m : t.max_displacement_m + 4 * g.largest_sphere_m;
  g.wall_species = 0;

  LoadedSpecimen loaded = load_normally(base, std::move(state), box, gravity_m_s2, c, g, t);
  const SimState sheared = shear_split_box(base, std::move(loaded), box, gravity_m_s2, c, g, t);
  t.escaped_spheres = escaped_spheres(sheared, g.radius_m);
  summarise_curve(t);
  return t;
}


MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma, const std::vector<double>& tau) {
  MohrCoulombFit f;
  const std::size_t n = std::min(sigma.size(), tau.size());
  if (n == 0) return f;
  if (n == 1) {
    f.phi_deg = std::atan2(tau[0], sigma[0]) * 180 / kPi;
    return f;
  }
  double ms = 0, mt = 0;
  for (std::size_t k = 0; k < n; ++k) ms += sigma[k], mt += tau[k];
  ms /= double(n), mt /= double(n);
  double sst = 0, sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (sigma[k] - ms) * (sigma[k] - ms);
    sxy += (sigma[k] - ms) * (tau[k] - mt);
    sst += (tau[k] - mt) * (tau[k] - mt);
  }
  const double slope = sxx > 0 ? sxy / sxx : 0.0;
  f.phi_deg = std::atan(slope) * 180 / kPi;
  f.cohesion_Pa = mt - slope * ms;
  double residual = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = tau[k] - (f.cohesion_Pa + slope * sigma[k]);
    residual += e * e;
  }
  f.r_squared = sst > 0 ? 1 - residual / sst : 1.0;
  return f;
}

}  // namespace soilunit::lab
