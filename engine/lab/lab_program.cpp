#include "lab/lab_program.hpp"
#include "core/version.hpp"

#include <chrono>

#include "core/measure.hpp"

namespace soilunit::lab {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json coefficients_json(const std::vector<PairCoefficients>& pairs) {
  nlohmann::json out = nlohmann::json::array();
  for (const PairCoefficients& c : pairs)
    out.push_back({{"NormK", c.norm_k}, {"ShearK", c.shear_k}, {"NDAMP", c.ndamp}, {"TDAMP", c.tdamp},
                   {"mu_sliding", c.mu_sliding}, {"mu_jamming", c.mu_jamming}, {"mu_rolling", c.mu_rolling},
                   {"GAMMA_N_m", c.capillary_gamma_N_m}, {"VOL", c.capillary_vol}, {"ANG_deg", c.capillary_angle_deg}});
  return out;
}

}  // namespace

PackResult pack_specimen(const LabConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  Simulation sim(config.model_for(config.packing), make_random_gas(config.specimen));
  PackResult r;
  r.compression = compress_isotropically(sim, config.packing_compression);
  r.time_step_s = sim.dt_s();
  r.time_step_limited_by_damping = sim.model().time_step_limited_by_damping;
  const SimState& s = sim.state();
  r.void_ratio = void_ratio(s);
  r.relative_density = relative_density(r.void_ratio, config.bounds);
  r.coordination = coordination_number(s);
  r.mechanical_coordination = mechanical_coordination_number(s);
  r.cell_height_m = s.domain.cell_m(2, 2);
  r.specimen.species = config.species();
  r.specimen.state = std::move(sim).take_state();
  r.wall_s = seconds_since(start);
  r.specimen.provenance = {
      {"config", config.source},
      {"soilunit_version", soilunit::version()},
      {"git_commit", soilunit::git_commit()},
      {"seed", config.specimen.seed},
      {"particles", config.specimen.particles},
      {"packing_pressure_Pa", config.packing_compression.pressure_Pa},
      {"packing_pairs", coefficients_json(config.packing.pair_coefficients)},
      {"packing_local_damping", config.packing.local_damping},
      {"converged", r.compression.converged},
      {"steps", r.compression.steps},
      {"void_ratio", r.void_ratio},
      {"wall_s", r.wall_s},
  };
  return r;
}

TriaxialTest run_triaxial(const LabConfig& config, const Specimen& specimen, double confining_Pa) {
  TriaxialTest t;
  t.confining_Pa = confining_Pa;
  SimState state = specimen.state;  // each confinement starts from the same packed specimen
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    state.particles.set_velocity(Index(i), Vec3::Zero());
    state.particles.set_angular_velocity(Index(i), Vec3::Zero());
  }
  Simulation sim(config.model_for(config.test), std::move(state));
  t.time_step_s = sim.dt_s();
  CompressionSettings consolidation = config.consolidation;
  consolidation.pressure_Pa = confining_Pa;
  t.consolidation = compress_isotropically(sim, consolidation);
  t.void_ratio0 = void_ratio(sim.state());
  t.relative_density0 = relative_density(t.void_ratio0, config.bounds);
  TriaxialSettings shear = config.triaxial;
  shear.confining_Pa = confining_Pa;
  t.run = shear_triaxial(sim, shear);
  t.properties = test_properties(t.run, confining_Pa);
  return t;
}

}  // namespace soilunit::lab
