#include "lab/periodic_tests.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "lab/specimen.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {
namespace {

using clock = std::chrono::steady_clock;

void require_periodic_box(const SimState& s, const char* test) {
  const Domain& d = s.domain;
  const bool box = (d.cell_m - Mat3(d.cell_m.diagonal().asDiagonal())).isZero(1e-12 * d.cell_m.norm());
  if (!(d.periodic[0] && d.periodic[1] && d.periodic[2]) || !box)
    throw InputError("", "/domain", std::string(test) + " needs a cell periodic along x, y and z with axis-aligned edges");
}

}  // namespace

GrainScale grain_scale(const SimModel& model, const SimState& s) {
  GrainScale g;
  const ParticleArrays& p = s.particles;
  if (p.size() == 0) return g;
  for (std::size_t i = 0; i < p.size(); ++i) {
    g.mean_diameter_m += 2 * p.radius_m[i];
    g.mean_density_kg_m3 += model.species[p.species[i]].density_kg_m3;
  }
  g.mean_diameter_m /= double(p.size());
  g.mean_density_kg_m3 /= double(p.size());
  return g;
}

double strain_rate_for_inertial_number(double inertial_number, const GrainScale& g, double pressure_Pa) {
  return inertial_number / (g.mean_diameter_m * std::sqrt(g.mean_density_kg_m3 / pressure_Pa));
}

CompressionResult compress_isotropically(Simulation& sim, const CompressionSettings& c) {
  require_periodic_box(sim.state(), "isotropic compression");
  const auto start = clock::now();
  SimState& s = sim.mutable_state();
  s.record_pair_forces = true;
  const GrainScale scale = grain_scale(sim.model().spec, s);
  const double cap = strain_rate_for_inertial_number(c.inertial_number, scale, c.pressure_Pa);
  CellControl control;
  control.target_stress_Pa = Vec3::Constant(c.pressure_Pa);
  control.gain = c.gain;
  sim.set_step_hook([&](Simulation& sm) {
    SimState& st = sm.mutable_state();
    const ServoReading r = servo_reading(st, st.domain.volume_m3());
    const bool gas = r.mean_stress_Pa() < 0.05 * c.pressure_Pa;
    control.max_strain_rate_1_s = gas ? cap * c.gas_rate_factor : cap;
    steer_cell(st.domain, control, r, sm.dt_s());
  });
  CompressionResult out;
  for (std::uint64_t done = 0; done < c.max_steps;) {
    const std::uint64_t chunk = std::min(c.check_every_steps, c.max_steps - done);
    sim.run(chunk);
    done += chunk;
    out.steps = done;
    const StressReport r = average_stress(s, s.domain.volume_m3());
    out.stress_Pa = r.stress_Pa;
    out.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), s, r.mean_contact_force_N);
    bool on_target = r.mean_contact_force_N > 0;
    for (int a = 0; a < 3; ++a) on_target = on_target && std::abs(r.stress_Pa(a, a) / c.pressure_Pa - 1) <= c.stress_tolerance;
    if (on_target && out.unbalanced_force_ratio <= c.unbalanced_force_tolerance) {
      out.converged = true;
      break;
    }
  }
  sim.set_step_hook(nullptr);
  s.domain.velocity_gradient_1_s = Mat3::Zero();
  out.kinetic_energy_J = kinetic_energy(s).total_kinetic_J();
  out.wall_s = seconds_since(start);
  return out;
}

TriaxialPoint measure_point(const Simulation& sim, const Mat3& cell0, double rate_1_s) {
  const SimState& s = sim.state();
  const double volume = s.domain.volume_m3();
  const StressReport r = average_stress(s, volume);
  TriaxialPoint pt;
  pt.axial_strain = 1 - s.domain.cell_m(2, 2) / cell0(2, 2);
  pt.volumetric_strain = 1 - volume / std::abs(cell0.determinant());
  pt.sigma_axial_Pa = r.stress_Pa(2, 2);
  pt.sigma_lateral_Pa = 0.5 * (r.stress_Pa(0, 0) + r.stress_Pa(1, 1));
  pt.q_Pa = pt.sigma_axial_Pa - pt.sigma_lateral_Pa;
  pt.p_Pa = r.stress_Pa.trace() / 3;
  pt.void_ratio = void_ratio(s);
  pt.coordination = coordination_number(s);
  pt.mechanical_coordination = mechanical_coordination_number(s);
  const double elastic = elastic_energy_J(sim.model(), s);
  pt.kinetic_energy_ratio = elastic > 0 ? kinetic_energy(s).total_kinetic_J() / elastic : 0.0;
  const GrainScale g = grain_scale(sim.model().spec, s);
  pt.inertial_number = pt.p_Pa > 0 ? rate_1_s * g.mean_diameter_m * std::sqrt(g.mean_density_kg_m3 / pt.p_Pa) : 0.0;
  pt.unbalanced_force_ratio = unbalanced_force_ratio(sim.model(), s, r.mean_contact_force_N);
  return pt;
}

TriaxialRun shear_triaxial(Simulation& sim, const TriaxialSettings& t) {
  require_periodic_box(sim.state(), "the periodic triaxial test");
  const auto start = clock::now();
  SimState& s = sim.mutable_state();
  s.record_pair_forces = true;
  const GrainScale scale = grain_scale(sim.model().spec, s);
  TriaxialRun run;
  run.axial_strain_rate_1_s = t.axial_strain_rate_1_s > 0
                                  ? t.axial_strain_rate_1_s
                                  : strain_rate_for_inertial_number(t.inertial_number, scale, t.confining_Pa);
  const double rate = run.axial_strain_rate_1_s;
  const Mat3 cell0 = s.domain.cell_m;
  CellControl control;
  control.stress_controlled = {true, true, false};
  control.target_stress_Pa = Vec3::Constant(t.confining_Pa);
  control.gain = t.gain;
  control.integral_gain = t.integral_gain;
  // Lateral strain rates stay of the order of the axial one: dilation is at
  // most a few times the axial rate in any granular test.
  control.max_strain_rate_1_s = 5 * rate;
  sim.set_step_hook([&](Simulation& sm) {
    SimState& st = sm.mutable_state();
    // Constant engineering rate: dH/dt = -rate H0, so L_zz = -rate H0 / H.
    control.strain_rate_1_s.z() = -rate * cell0(2, 2) / st.domain.cell_m(2, 2);
    steer_cell(st.domain, control, servo_reading(st, st.domain.volume_m3()), sm.dt_s());
  });
  run.curve.push_back(measure_point(sim, cell0, rate));
  const double dt = sim.dt_s();
  const auto steps_for = [&](double strain) { return std::uint64_t(std::ceil(strain / (rate * dt))); };
  const std::uint64_t total = steps_for(t.max_axial_strain);
  const std::uint64_t every = std::max<std::uint64_t>(1, steps_for(t.record_every_strain));
  for (std::uint64_t done = 0; done < total;) {
    const std::uint64_t chunk = std::min(every, total - done);
    sim.run(chunk);
    done += chunk;
    run.curve.push_back(measure_point(sim, cell0, rate));
  }
  sim.set_step_hook(nullptr);
  s.domain.velocity_gradient_1_s = Mat3::Zero();
  run.steps = total;
  run.wall_s = seconds_since(start);
  return run;
}

}  // namespace soilunit::lab
