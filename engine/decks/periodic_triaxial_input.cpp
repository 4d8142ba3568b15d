#include "decks/periodic_triaxial_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "measure/measure.hpp"

namespace soilunit::decks {
namespace {

/// "70000Pa"; a confinement with a fraction keeps the digits that tell it
/// apart ("70000p25Pa" for 70000.25), so no two confinements share a file.
std::string confinement_name(double confining_Pa) {
  char b[40];
  if (confining_Pa == std::floor(confining_Pa) && std::abs(confining_Pa) < 1e15) {
    std::snprintf(b, sizeof b, "%.0fPa", confining_Pa);
    return b;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, confining_Pa);
    if (std::strtod(b, nullptr) == confining_Pa) break;
  }
  std::string name = b;
  std::replace(name.begin(), name.end(), '.', 'p');
  name.erase(std::remove(name.begin(), name.end(), '+'), name.end());
  return name + "Pa";
}

}  // namespace

std::string deck_number(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

double smallest_radius_m(const lab::LabConfig& config) {
  double r = config.specimen.grains.front().radius_m;
  for (const lab::GrainClass& g : config.specimen.grains) r = std::min(r, g.radius_m);
  return r;
}

TestScale test_scale(const lab::LabConfig& config, const lab::Specimen& specimen) {
  SimState state = specimen.state;
  state.record_pair_forces = true;
  Simulation sim(config.model_for(config.test), std::move(state));
  sim.run(1);
  TestScale t;
  t.dt_s = sim.dt_s();
  t.critical_dt_s = sim.model().critical_time_step_s;
  t.grains = lab::grain_scale(sim.model().spec, sim.state());
  const StressReport r = average_stress(sim.state(), sim.state().domain.volume_m3());
  t.stiffness_Pa = r.axial_stiffness_Pa;
  for (int a = 0; a < 3; ++a)
    if (!(r.axial_stiffness_Pa[a] > 0) || !std::isfinite(r.axial_stiffness_Pa[a]))
      throw std::invalid_argument(config.source + ": the specimen has no contact network to scale the deck's servo "
                                  "by (affine stiffness " + deck_number(r.axial_stiffness_Pa[a]) + " Pa on axis " +
                                  std::to_string(a) + "); write decks of packed specimens");
  t.viscosity_Pa_s = r.axial_viscosity_Pa_s;
  return t;
}

void require_periodic_cell(const lab::LabConfig& config, const lab::Specimen& specimen, const char* engine_title) {
  if (config.apparatus != lab::TriaxialApparatus::kPeriodicCell)
    throw std::invalid_argument(config.source + ": the " + engine_title + " triaxial deck is the periodic cell's; " +
                                "this config's apparatus is " + lab::apparatus_name(config.apparatus));
  const Domain& d = specimen.state.domain;
  if (!(d.periodic[0] && d.periodic[1] && d.periodic[2]))
    throw std::invalid_argument(config.source + ": the periodic triaxial deck needs a specimen packed in a periodic cell");
}

std::vector<DeckRun> periodic_triaxial_runs(const lab::LabConfig& config, const std::string& log_suffix) {
  std::vector<DeckRun> runs;
  for (double confining : config.confining_Pa) {
    const std::string name = confinement_name(confining);
    runs.push_back({confining, "in.triaxial_" + name, "curve_" + name + ".txt", "log_" + name + "." + log_suffix});
  }
  return runs;
}

EngineDeck periodic_triaxial_deck(const std::string& engine, const lab::LabConfig& config,
                                  const lab::Specimen& specimen, const std::string& data_file_text,
                                  const EngineInputHead& head) {
  EngineDeck deck;
  deck.engine = engine;
  deck.files.push_back({"specimen.data", data_file_text});
  const TestScale scale = test_scale(config, specimen);
  for (const DeckRun& run : periodic_triaxial_runs(config, engine)) {
    deck.files.push_back({run.input, periodic_triaxial_input(config, specimen, scale, run.confining_Pa, run, head)});
    deck.runs.push_back(run);
  }
  return deck;
}

std::string periodic_triaxial_input(const lab::LabConfig& config, const lab::Specimen& specimen,
                                    const TestScale& scale, double confining_Pa, const DeckRun& run,
                                    const EngineInputHead& head) {
  const lab::TriaxialSettings& t = config.triaxial;
  const double rate = t.axial_strain_rate_1_s > 0
                          ? t.axial_strain_rate_1_s
                          : lab::strain_rate_for_inertial_number(t.inertial_number, scale.grains, confining_Pa);
  const double dt = scale.dt_s;
  const Mat3& cell = specimen.state.domain.cell_m;
  const double edge = std::max({cell(0, 0), cell(1, 1), cell(2, 2)});
  // A wave crosses a grain in about dt_c / 2: sqrt(m / k) per contact.
  const double critical = scale.critical_dt_s > 0 ? scale.critical_dt_s : dt / config.time_step_factor;
  const double transit_steps = edge / scale.grains.mean_diameter_m * critical / (2 * dt);
  // L = e / tau + sum_steps(e) dt / (4 tau^2), e = (sigma - P) / C: the
  // error closes in tau if the network responded affinely (it responds
  // softer, so slower), the integral carries a steady rate after 4 tau.
  const double tau_s = 3 * transit_steps * dt;
  const double gain = 1.0 / tau_s, integral_gain = dt / (4 * tau_s * tau_s);
  // Consolidation deforms affinely (remap x), so it takes soilunit's own law:
  // L = g (sigma - P) / (C dt + eta), g the config's consolidation gain.
  Vec3 consolidation_gain;
  for (int a = 0; a < 3; ++a)
    consolidation_gain[a] = config.consolidation.gain * scale.stiffness_Pa[a] /
                            (scale.stiffness_Pa[a] * dt + scale.viscosity_Pa_s[a]);
  const auto steps_for = [&](double strain) { return std::uint64_t(std::ceil(strain / (rate * dt))); };
  const std::uint64_t shear_steps = steps_for(t.max_axial_strain);
  const std::uint64_t every = std::max<std::uint64_t>(1, steps_for(t.record_every_strain));
  const lab::CompressionSettings& c = config.consolidation;
  const std::uint64_t chunk = std::max<std::uint64_t>(c.check_every_steps, 10 * std::uint64_t(transit_steps));
  const std::uint64_t chunks = std::max<std::uint64_t>(1, c.max_steps / chunk);
  const auto number = deck_number;

  std::ostringstream d;
  d << "# soilunit periodic triaxial test at " << number(confining_Pa) << " Pa (docs/decks.md)\n"
    << head.setup << "timestep " << number(dt) << "\nfix move all nve/sphere\n" << head.stress_compute
    << "thermo 1000\n"
    // The unbalanced-force ratio of soilunit's stop rule, estimated: the mean
    // |net force| over the mean contact force, the latter from the stress,
    // 3 p V / (N_c d) (Love-Weber with branch vectors of one mean diameter).
    << "compute contacts all contact/atom\ncompute contact_count all reduce sum c_contacts\n"
    << "variable net_force atom sqrt(fx*fx+fy*fy+fz*fz)\ncompute net_force_mean all reduce ave v_net_force\n"
    << "variable unbalanced equal c_net_force_mean*c_contact_count*" << number(scale.grains.mean_diameter_m)
    << "/(2*(c_stress[1]+c_stress[2]+c_stress[3])*vol+1e-300)\n"
    // thermo at every run's end keeps the computes current for the checks between runs.
    << "thermo_style custom step ke c_stress[1] c_stress[2] c_stress[3] lx ly lz c_contact_count c_net_force_mean "
       "v_unbalanced\n"
    << "variable P equal " << number(confining_Pa) << "\n"
    // The cap on a servo-held edge: consolidation as soilunit's, an inertial
    // number at P (quasi-static: a faster one compacts the specimen more);
    // shearing five times the axial rate (lab/periodic_tests.cpp).
    // While the mean stress is below 5% of P (a gas), gas_rate_factor times that, as soilunit's.
    << "variable rate_cap equal "
    << number(lab::strain_rate_for_inertial_number(config.consolidation.inertial_number, scale.grains, confining_Pa))
    << "*(1+" << number(config.consolidation.gas_rate_factor - 1) << "*((c_stress[1]+c_stress[2]+c_stress[3])/3<"
    << number(0.05 * confining_Pa) << "))\n";
  // The servo: e = (sigma - P) / C per axis, its running mean (the integral), the capped rate.
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    d << "variable e" << axes[a] << " equal (c_stress[" << a + 1 << "]-v_P)/" << number(scale.stiffness_Pa[a])
      << "\n";
  }
  d << "variable servo_start equal 0\n";
  // The integral only while shearing: consolidation ends at rest (as
  // soilunit's, cell_servo.hpp), and an integral wound up along its ramp
  // overshot the confinement by half and compacted the specimen.
  const auto servo = [&](const char* fix_name, bool integral, const Vec3& proportional) {
    std::ostringstream s;
    // Also what makes the engine tally the virial on every step, which the
    // servo's variables read.
    s << "fix " << fix_name << " all ave/time 1 1 1 v_ex v_ey v_ez ave running\n";
    for (int a = 0; a < 3; ++a) {
      const std::string x = axes[a];
      s << "variable r" << x << " equal " << number(proportional[a]) << "*v_e" << x;
      if (integral)
        s << "+" << number(integral_gain) << "*f_" << fix_name << "[" << a + 1 << "]*(step-v_servo_start+1)";
      s << "\n"
        << "variable L" << x << " equal v_r" << x << "+(v_rate_cap-v_r" << x << ")*(v_r" << x
        << ">v_rate_cap)+(-v_rate_cap-v_r" << x << ")*(v_r" << x << "<-v_rate_cap)\n"
        << "variable v" << x << " equal v_L" << x << "*l" << x << "\n"
        // fix deform's variable style takes the change of edge since the run began.
        << "variable d" << x << " equal l" << x << "-v_l" << x << "0+v_v" << x << "*dt\n";
    }
    return s.str();
  };
  d << "# consolidation: all three edges servo-controlled, in chunks of " << chunk << " steps\n"
    << "variable servo_start equal $(step)\n"
    << servo("integral_c", false, consolidation_gain) << "variable chunk loop " << chunks << "\nlabel consolidate\n"
    << "variable lx0 equal $(lx)\nvariable ly0 equal $(ly)\nvariable lz0 equal $(lz)\n"
    << "fix cell all deform 1 x variable v_dx v_vx y variable v_dy v_vy z variable v_dz v_vz remap x\n"
    << "run " << chunk << "\nunfix cell\n"
    << "if \"$(abs(c_stress[1]/v_P-1)) < " << number(c.stress_tolerance) << " && $(abs(c_stress[2]/v_P-1)) < "
    << number(c.stress_tolerance) << " && $(abs(c_stress[3]/v_P-1)) < " << number(c.stress_tolerance)
    << " && $(v_unbalanced) < " << number(c.unbalanced_force_tolerance)
    << "\" then \"jump SELF consolidated\"\nnext chunk\njump SELF consolidate\n"
    << "print \"SOILUNIT_ERROR consolidation at " << number(confining_Pa) << " Pa did not converge in "
    << chunks * chunk << " steps\"\njump SELF soilunit_end\nlabel consolidated\nunfix integral_c\n";
  // Both engines print $(...) with 20 significant digits.
  const std::string row = " $(lx) $(ly) $(lz) $(c_stress[1]) $(c_stress[2]) $(c_stress[3])";
  // The consolidated state is the curve's first row, written while the
  // stress compute is current (before the step counter restarts).
  d << "# shearing: z at a constant engineering rate, x and y servo-held\n"
    << "print \"# step lx_m ly_m lz_m sxx_Pa syy_Pa szz_Pa (virial, compression positive)\" file " << run.curve
    << " screen no\nprint \"# consolidation_steps $(step)\" append " << run.curve << " screen no\n"
    << "print \"0" << row << "\" append " << run.curve << " screen no\n"
    << "reset_timestep 0\nvariable servo_start equal 0\nvariable rate_cap equal " << number(5 * rate) << "\n"
    << servo("integral_s", true, Vec3::Constant(gain))
    << "variable lx0 equal $(lx)\nvariable ly0 equal $(ly)\n"
    // The affine field of the axial rate added to what consolidation left
    // (soilunit's velocities are peculiar to that field and carry over).
    << "velocity all ramp vz $(" << number(rate) << "*lz/2) $(-" << number(rate)
    << "*lz/2) z $(zlo) $(zhi) sum yes units box\n"
    << "fix cell all deform 1 x variable v_dx v_vx y variable v_dy v_vy z erate " << number(-rate) << " remap v\n"
    << "fix curve all print " << every << " \"$(step)" << row << "\" append " << run.curve << " screen no\n"
    << "run " << shear_steps << "\n";
  // The final state, as soilunit records it, when the last chunk is short.
  if (shear_steps % every != 0) d << "print \"$(step)" << row << "\" append " << run.curve << " screen no\n";
  d << "print \"SOILUNIT_DONE\"\nlabel soilunit_end\n";
  return d.str();
}

}  // namespace soilunit::decks
