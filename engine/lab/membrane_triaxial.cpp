#include "lab/membrane_triaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "contact/kernels.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "lab/membrane_chamber.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {
namespace {

using clock = std::chrono::steady_clock;

enum : std::size_t { kBottomPlate = 0, kTopPlate = 1, kBottomLip = 2, kTopLip = 3 };

/// A plate's lip: a ring of the specimen's radius standing `height_m` from
/// the face into the specimen, touching the membrane only. It keeps the
/// membrane next to the clamp from folding over the specimen's corner, as
/// the platen's side does under a laboratory membrane.
WallSpec lip(const char* name, double z_m, double radius_m, double axial_min_m, double axial_max_m,
             std::uint16_t membrane_species) {
  WallSpec w;
  w.name = name;
  w.shape = WallShape::kRing;
  w.point_m = Vec3(0, 0, z_m);
  w.direction = Vec3::UnitZ();
  w.radius_m = radius_m;
  w.ring = {axial_min_m, axial_max_m, 0.0, false};
  w.species = 0;
  w.transparent_to_species = ~(std::uint64_t(1) << membrane_species);
  return w;
}

struct PlateForces {
  double top_N = 0, bottom_N = 0;  ///< compressive, grains only
  double top_springs_N = 0;        ///< the top plate's grain contacts' k_N delta
  double top_stiffness_N_m = 0;    ///< and their sum of k_N
};

/// The plates' forces from the grains alone (the membrane rests on them too).
PlateForces grain_plate_forces(const CompiledModel& model, const SimState& s, std::uint16_t membrane_species) {
  PlateForces f;
  const WallContacts& wc = s.wall_contacts;
  const ParticleArrays& p = s.particles;
  for (std::size_t k = 0; k < wc.size(); ++k) {
    const Index q = wc.particle[k];
    if (!wc.touching[k] || p.species[q] == membrane_species) continue;
    if (wc.wall[k] == kBottomPlate) f.bottom_N += wc.force_z[k];
    if (wc.wall[k] != kTopPlate) continue;
    f.top_N -= wc.force_z[k];
    const WallSpec& spec = model.spec.walls[kTopPlate];
    const PairConstants& c = model.pair_table[spec.species * model.spec.species.size() + p.species[q]];
    const double k_n = contact::linear_normal_stiffness(
        c.norm_k_factor, c.absolute_kn_N_m, model.spec.species[spec.species].bulk_modulus_Pa() * p.radius_m[q],
        p.bulk_radius_N_m[q]);
    const double overlap = -wall_gap(spec, s.walls[kTopPlate], p.position(q), p.radius_m[q]).gap_m;
    f.top_springs_N += k_n * overlap;
    f.top_stiffness_N_m += k_n;
  }
  return f;
}

/// Grain–grain coordination and the mechanical one (rattlers with fewer
/// than two grain contacts left out with their contacts, Thornton 2000).
std::pair<double, double> grain_coordination(const SimState& s, std::uint16_t membrane_species,
                                             std::size_t grains) {
  const PairContacts& pc = s.pairs;
  const std::vector<std::uint16_t>& species = s.particles.species;
  std::vector<int> count(s.particles.size(), 0);
  auto grain_pair = [&](std::size_t k) {
    return pc.touching[k] == 1 && species[pc.i[k]] != membrane_species && species[pc.j[k]] != membrane_species;
  };
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < pc.size(); ++k)
    if (grain_pair(k)) ++count[pc.i[k]], ++count[pc.j[k]], ++contacts;
  std::size_t kept_contacts = 0, kept = 0;
  for (std::size_t k = 0; k < pc.size(); ++k)
    if (grain_pair(k) && count[pc.i[k]] >= 2 && count[pc.j[k]] >= 2) ++kept_contacts;
  for (std::size_t i = 0; i < count.size(); ++i)
    if (species[i] != membrane_species && count[i] >= 2) ++kept;
  return {grains ? 2.0 * double(contacts) / double(grains) : 0.0,
          kept ? 2.0 * double(kept_contacts) / double(kept) : 0.0};
}

double mean_contact_force_N(const SimState& s) { return average_stress(s, 1.0).mean_contact_force_N; }

/// The grains' lateral stress over the cell pressure, measured on the
/// membrane spheres between the two lips: the inward push of their contacts
/// on the grains over the inward load of the pressure on them. 1 while the
/// sleeve is slack; above 1 where a barrel stretches its hoops, whose tension
/// then confines the specimen too (what ASTM's membrane correction
/// estimates; here it is measured).
double lateral_over_cell_pressure(const SimModel& model, const SimState& s, std::size_t grains, double lip_m) {
  const ParticleArrays& p = s.particles;
  const double z_low = s.walls[kBottomPlate].point_m.z() + lip_m, z_high = s.walls[kTopPlate].point_m.z() - lip_m;
  auto counted = [&](Index i) { return std::size_t(p.id[i]) >= grains && p.z[i] > z_low && p.z[i] < z_high; };
  auto outward = [&](Index i) {
    const double rho = std::hypot(p.x[i], p.y[i]);
    return Vec3(p.x[i] / rho, p.y[i] / rho, 0);
  };
  double pressure_load = 0, grain_push = 0;
  const std::vector<Index>& at = s.ids.index_of_id;
  for (const PressureFace& face : model.pressure_faces) {
    const Index a = at[face.a], b = at[face.b], c = at[face.c];
    const Vec3 area = 0.5 * (p.position(b) - p.position(a)).cross(p.position(c) - p.position(a));
    for (Index q : {a, b, c})
      if (counted(q)) pressure_load += area.dot(outward(q)) / 3.0;  // times p: the inward load
  }
  const PairContacts& pc = s.pairs;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] != 1) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const bool i_sleeve = std::size_t(p.id[i]) >= grains, j_sleeve = std::size_t(p.id[j]) >= grains;
    if (i_sleeve == j_sleeve) continue;
    const Index sleeve = i_sleeve ? i : j;
    if (!counted(sleeve)) continue;
    const Vec3 on_j = pc.load[k].force();
    const Vec3 on_sleeve = j_sleeve ? on_j : Vec3(-on_j);
    grain_push += on_sleeve.dot(outward(sleeve));  // the grains push it out as hard as it pushes them in
  }
  return pressure_load > 0 ? grain_push / (s.face_pressure_Pa * pressure_load) : 1.0;
}




/// The cell around the chamber's specimen: plates, lips, the bonded
/// membrane, and the simulation that runs them.
struct MembraneCell {
  Simulation sim;
  MembraneLayout layout;
  GrainScale scale;
  std::size_t grains;  ///< the specimen's spheres come first, the membrane's after
  std::uint16_t membrane_species;
  double lip_height_m;
  double z_top_m;         ///< the specimen's height as chambered [m]
  double solid_m3;        ///< the grains' volume
  double half_sphere_m3;  ///< half a membrane sphere's volume

  SimState& state() { return sim.mutable_state(); }
  /// The cell pressure acts on the surface through the membrane spheres'
  /// centres, so that surface bounds the region whose mean axial stress the
  /// top plate's force gives (with sigma_3 = the pressure, the region's
  /// boundary tractions balance).
  double region_volume() { return membrane_geometry(state(), layout).centre_volume_m3; }
  double region_area() {
    return region_volume() / (state().walls[kTopPlate].point_m.z() - state().walls[kBottomPlate].point_m.z());
  }
  /// The specimen's pore volume is the region's less the grains and the
  /// inner halves of the membrane spheres between the plates (they nest into
  /// the hollows of the grains' surface).
  double membrane_inside_m3() {
    const SimState& st = state();
    const double z_low = st.walls[kBottomPlate].point_m.z(), z_high = st.walls[kTopPlate].point_m.z();
    std::size_t inside = 0;
    for (std::size_t i = grains; i < st.particles.size(); ++i)
      inside += st.particles.z[i] > z_low && st.particles.z[i] < z_high ? 1 : 0;
    return double(inside) * half_sphere_m3;
  }
  /// The top lip and the clamped top ring ride with the top plate.
  void carry_top_ring(SimState& x, double dt_s) const {
    const WallState& top = x.walls[kTopPlate];
    x.walls[kTopLip].velocity_m_s = top.velocity_m_s;
    const double z_next = top.point_m.z() + top.velocity_m_s.z() * dt_s;
    for (ParticleId id : layout.rings.back()) {
      const Index i = x.ids.index_of_id[id];
      x.particles.z[i] = z_next;
      x.particles.vz[i] = top.velocity_m_s.z();
    }
  }
};

/// Step 2: plates and membrane around the chambered specimen.
MembraneCell build_cell(const SimModel& base, ChamberedSpecimen chambered, const MembraneTriaxialSettings& c,
                        MembraneTriaxialTest& t) {
  SimState s = std::move(chambered.state);
  const double radius = chambered.radius_m;
  const std::size_t grains = s.particles.size();
  t.specimen_spheres = grains;
  t.specimen_radius_m = radius;
  double z_top = 0, r_max = 0, solid = 0;
  for (std::size_t i = 0; i < grains; ++i) {
    const double r = s.particles.radius_m[i];
    z_top = std::max(z_top, s.particles.z[i] + r);
    r_max = std::max(r_max, r);
    solid += 4.0 / 3.0 * kPi * r * r * r;
  }
  SimModel m = base;
  m.gravity_m_s2 = Vec3::Zero();
  const std::size_t n = m.species.size();
  const auto membrane_species = std::uint16_t(n);
  Species membrane_material{"membrane", c.membrane.density_kg_m3, 1e7, 0.3};  // E, nu: unused by absolute stiffnesses
  m.species.push_back(membrane_material);
  PairCoefficients mc;
  mc.norm_k = -c.membrane.contact_stiffness_N_m;
  mc.shear_k = c.membrane.shear_stiffness_ratio;
  mc.ndamp = c.membrane.contact_ndamp;
  mc.mu_sliding = c.membrane.friction;
  std::vector<PairCoefficients> pairs((n + 1) * (n + 1), mc);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) pairs[a * (n + 1) + b] = base.pair_coefficients[a * n + b];
  if (c.membrane.wrinkles) {
    // No self-contact: a spring a billionth as stiff and frictionless (the
    // contact law has no "off"; this one's force is below any resolution).
    PairCoefficients& self = pairs.back();
    self.norm_k = -1e-9 * c.membrane.contact_stiffness_N_m;
    self.mu_sliding = 0;
  }
  m.pair_coefficients = std::move(pairs);
  const double lip_height = 2 * c.membrane.sphere_radius_m;  // about the first free ring
  m.walls = {plate("bottom_plate", 0.0, Vec3::UnitZ()), plate("top_plate", z_top, -Vec3::UnitZ()),
             lip("bottom_lip", 0.0, radius, 0.0, lip_height, membrane_species),
             lip("top_lip", z_top, radius, -lip_height, 0.0, membrane_species)};
  const MembraneLayout layout =
      build_membrane(c.membrane, membrane_species, radius, 0.0, z_top, ParticleId(grains), m, s);
  t.membrane_spheres = s.particles.size() - grains;
  t.sheet_stiffness_N_m = sheet_stiffness_N_m(c.membrane);
  fit_domain(s, 2 * radius + 4 * r_max, -4 * r_max, z_top + 4 * r_max);
  s.record_pair_forces = true;
  const double r_m = c.membrane.sphere_radius_m;
  return MembraneCell{Simulation(std::move(m), std::move(s)), layout, chambered.scale, grains, membrane_species,
                      lip_height, z_top, solid, 2.0 / 3.0 * kPi * r_m * r_m * r_m};
}

/// Consolidation: the cell pressure ramps up from the mould's to sigma_3, the
/// top plate servoed on the grains' springs, until the plate's stress and the
/// unbalanced force settle.
void consolidate(MembraneCell& cell, double sigma3, const MembraneTriaxialSettings& c, MembraneTriaxialTest& t) {
  Simulation& sim = cell.sim;
  SimState& st = cell.state();
  const double dt = sim.dt_s();
  const auto consolidation_start = clock::now();
  const double p_start = t.mould_pressure_Pa;
  const double rate = strain_rate_for_inertial_number(c.consolidation_inertial_number, cell.scale, sigma3);
  const double max_plate_speed = rate * cell.z_top_m;
  const auto ramp_steps = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(0.01 / rate / dt)));
  const std::uint64_t step0 = st.step;
  double area_m2 = cell.region_area();  // refreshed at every check
  sim.set_step_hook([&](Simulation& sm) {
    SimState& x = sm.mutable_state();
    const double done = std::min(1.0, double(x.step - step0) / double(ramp_steps));
    x.face_pressure_Pa = p_start + (sigma3 - p_start) * done;
    // The stiffness-scaled servo of walls.hpp on the grains' springs, on a
    // target that follows the ramp.
    const PlateForces f = grain_plate_forces(sm.model(), x, cell.membrane_species);
    const double error_N = x.face_pressure_Pa * area_m2 - f.top_springs_N;
    double speed = f.top_stiffness_N_m > 0 ? 0.1 * error_N / (f.top_stiffness_N_m * dt)
                                           : (error_N > 0 ? max_plate_speed : -max_plate_speed);
    speed = std::clamp(speed, -max_plate_speed, max_plate_speed);
    x.walls[kTopPlate].velocity_m_s = Vec3(0, 0, -speed);
    cell.carry_top_ring(x, dt);
  });
  for (std::uint64_t done = 0; done < c.max_consolidation_steps;) {
    const std::uint64_t chunk = std::min(c.check_every_steps, c.max_consolidation_steps - done);
    sim.run(chunk);
    done += chunk;
    t.consolidation.steps = done;
    area_m2 = cell.region_area();
    const double sigma_top = grain_plate_forces(sim.model(), st, cell.membrane_species).top_N / area_m2;
    t.consolidation.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), st, mean_contact_force_N(st));
    t.consolidation.stress_Pa = Vec3(sigma3, sigma3, sigma_top).asDiagonal();
    if (done >= ramp_steps && std::abs(sigma_top / sigma3 - 1) <= c.stress_tolerance &&
        t.consolidation.unbalanced_force_ratio <= c.unbalanced_force_tolerance) {
      t.consolidation.converged = true;
      break;
    }
  }
  t.consolidation.kinetic_energy_J = kinetic_energy(st).total_kinetic_J();
  t.consolidation.wall_s = seconds_since(consolidation_start);
  sim.set_step_hook({});  // its captures end here
}

/// Step 3: shearing at a constant platen speed under the cell pressure.
void shear_at_constant_speed(MembraneCell& cell, double sigma3, const TriaxialSettings& shear,
                             const VoidRatioBounds& bounds, MembraneTriaxialTest& t) {
  Simulation& sim = cell.sim;
  SimState& st = cell.state();
  const double dt = sim.dt_s();
  const auto shear_start = clock::now();
  const double height0 = st.walls[kTopPlate].point_m.z() - st.walls[kBottomPlate].point_m.z();
  t.specimen_height_m = height0;
  const double strain_rate = shear.axial_strain_rate_1_s > 0
                                 ? shear.axial_strain_rate_1_s
                                 : strain_rate_for_inertial_number(shear.inertial_number, cell.scale, sigma3);
  t.run.axial_strain_rate_1_s = strain_rate;
  const double platen_speed = strain_rate * height0;
  st.walls[kTopPlate].velocity_m_s = Vec3(0, 0, -platen_speed);
  st.face_pressure_Pa = sigma3;
  sim.set_step_hook([&](Simulation& sm) { cell.carry_top_ring(sm.mutable_state(), dt); });
  const double volume0 = cell.region_volume();
  // The ratio of the slack sleeve, after consolidation (its bonds carry
  // tension only and the specimen has just shrunk: sigma_3 is the pressure),
  // differs from 1 by the count's edges at the lips, a few per cent; it
  // calibrates the measurement.
  const double slack_ratio = lateral_over_cell_pressure(sim.model().spec, st, cell.grains, cell.lip_height_m);
  t.slack_lateral_ratio = slack_ratio;
  auto measure = [&]() {
    TriaxialPoint pt;
    const double volume = cell.region_volume();
    const double height = st.walls[kTopPlate].point_m.z() - st.walls[kBottomPlate].point_m.z();
    const PlateForces f = grain_plate_forces(sim.model(), st, cell.membrane_species);
    pt.axial_strain = 1 - height / height0;
    pt.volumetric_strain = 1 - volume / volume0;
    pt.sigma_axial_Pa = f.top_N / (volume / height);
    pt.sigma_lateral_Pa =
        sigma3 * lateral_over_cell_pressure(sim.model().spec, st, cell.grains, cell.lip_height_m) / slack_ratio;
    pt.q_Pa = pt.sigma_axial_Pa - pt.sigma_lateral_Pa;
    pt.p_Pa = (pt.sigma_axial_Pa + 2 * pt.sigma_lateral_Pa) / 3;
    pt.void_ratio = (volume - cell.membrane_inside_m3()) / cell.solid_m3 - 1;
    std::tie(pt.coordination, pt.mechanical_coordination) = grain_coordination(st, cell.membrane_species, cell.grains);
    const double elastic = elastic_energy_J(sim.model(), st);
    pt.kinetic_energy_ratio = elastic > 0 ? kinetic_energy(st).total_kinetic_J() / elastic : 0.0;
    pt.inertial_number =
        pt.p_Pa > 0 ? strain_rate * cell.scale.mean_diameter_m * std::sqrt(cell.scale.mean_density_kg_m3 / pt.p_Pa) : 0;
    pt.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), st, mean_contact_force_N(st));
    if (pt.axial_strain > 0.01 && f.top_N > 0)
      t.max_plate_force_mismatch = std::max(t.max_plate_force_mismatch, std::abs(f.bottom_N / f.top_N - 1));
    return pt;
  };
  t.run.curve.push_back(measure());
  t.void_ratio0 = t.run.curve.front().void_ratio;
  t.relative_density0 = relative_density(t.void_ratio0, bounds);
  t.profile_consolidated = membrane_profile(st, cell.layout);
  t.consolidated_state = st;
  const double step_strain = platen_speed * dt / height0;
  const auto total = std::uint64_t(std::ceil(shear.max_axial_strain / step_strain));
  const auto every = std::max<std::uint64_t>(1, std::uint64_t(std::llround(shear.record_every_strain / step_strain)));
  for (std::uint64_t done = 0; done < total;) {
    const std::uint64_t chunk = std::min(every, total - done);
    sim.run(chunk);
    done += chunk;
    t.run.curve.push_back(measure());
  }
  t.run.steps = total;
  t.run.wall_s = seconds_since(shear_start);
  t.profile_final = membrane_profile(st, cell.layout);
  t.final_state = st;
  sim.set_step_hook({});  // its captures end here
}

}  // namespace

MembraneTriaxialTest run_membrane_triaxial(const SimModel& base, const SimState& specimen, double container_radius_m,
                                           double sigma3, const MembraneTriaxialSettings& c,
                                           const TriaxialSettings& shear, const VoidRatioBounds& bounds) {
  MembraneTriaxialTest t;
  t.confining_Pa = sigma3;
  // 1. Map the specimen into the chamber.
  ChamberedSpecimen chambered = chamber_specimen(base, specimen, container_radius_m, sigma3, c, t);
  // 2. Plates and membrane.
  MembraneCell cell = build_cell(base, std::move(chambered), c, t);
  t.time_step_s = cell.sim.dt_s();
  consolidate(cell, sigma3, c, t);
  // 3. Shearing at a constant platen speed.
  shear_at_constant_speed(cell, sigma3, shear, bounds, t);
  return t;
}

}  // namespace soilunit::lab
