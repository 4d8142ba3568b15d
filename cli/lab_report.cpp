#include "lab_report.hpp"

#include <omp.h>

#include <iostream>

#include "core/error.hpp"
#include "core/text_format.hpp"

namespace soilunit {

using nlohmann::json;

bool is_lab_output(const std::string& name) {
  auto ends_with = [&](const char* tail) {
    const std::string t(tail);
    return name.size() > t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  return name == "specimen.json" || name == "pack_summary.json" || name == "summary.json" ||
         ((name.rfind("curve_", 0) == 0 || name.rfind("barrel_", 0) == 0) && ends_with(".csv")) ||
         (name.rfind("membrane_", 0) == 0 && ends_with(".vtk"));
}

json compression_json(const lab::CompressionResult& c) {
  return {{"converged", c.converged},
          {"steps", c.steps},
          {"stress_Pa", {c.stress_Pa(0, 0), c.stress_Pa(1, 1), c.stress_Pa(2, 2)}},
          {"unbalanced_force_ratio", c.unbalanced_force_ratio},
          {"kinetic_energy_J", c.kinetic_energy_J},
          {"wall_s", c.wall_s}};
}

namespace {

bool in_cylinder(const lab::LabConfig& config) { return config.packing_method == lab::PackingMethod::kGravityCylinder; }

}  // namespace

json pack_json(const lab::LabConfig& config, const lab::PackResult& r) {
  json out = {{"config", config.source},
              {"method", in_cylinder(config) ? "gravity_cylinder" : "isotropic_periodic"},
              {"particles", r.specimen.state.particles.size()},
              {"per_class", lab::particles_per_class(config.specimen)},
              {"seed", config.specimen.seed},
              {"void_ratio", r.void_ratio},
              {"D_rel", r.relative_density},
              {"e_max", config.bounds.e_max},
              {"e_min", config.bounds.e_min},
              {"coordination", r.coordination},
              {"mechanical_coordination", r.mechanical_coordination},
              {"time_step_s", r.time_step_s},
              {"time_step_limited_by_damping", r.time_step_limited_by_damping},
              {"time_step_limited_by_tangential_spring", r.time_step_limited_by_tangential_spring},
              {"time_step_limited_by_rolling", r.time_step_limited_by_rolling},
              {"local_damping", config.packing.local_damping},
              {"wall_s", r.wall_s},
              {"threads", omp_get_max_threads()}};
  if (in_cylinder(config)) {
    const lab::DepositionResult& d = r.deposition;
    out["specimen_height_m"] = r.cell_height_m;
    out["container"] = {{"radius_m", config.container.radius_m}, {"height_m", config.container.height_m}};
    out["fill_fraction"] = r.cell_height_m / config.container.height_m;
    out["gravity_m_s2"] = config.deposition.gravity_m_s2;
    out["void_ratio_bulk"] = r.void_ratio_bulk;
    out["void_ratio_definition"] =
        "core: slab from 2 d above the floor to 2 d below the mean surface, spheres cut exactly; bulk: up to the "
        "mean surface (specimen_height_m)";
    out["deposition"] = {{"converged", d.converged},
                         {"steps", d.steps},
                         {"unbalanced_force_ratio", d.unbalanced_force_ratio},
                         {"unbalanced_force_tolerance", config.deposition.unbalanced_force_tolerance},
                         {"kinetic_energy_ratio", d.kinetic_energy_ratio},
                         {"kinetic_energy_tolerance", config.deposition.kinetic_energy_tolerance},
                         {"kinetic_energy_ratio_definition", "2 KE_translational / sum(m g d), the mean v^2 / (g d)"},
                         {"wall_s", d.wall_s}};
  } else {
    out["packing_pressure_Pa"] = config.packing_compression.pressure_Pa;
    out["cell_height_m"] = r.cell_height_m;
    out["compression"] = compression_json(r.compression);
  }
  return out;
}

void print_pack(const lab::PackResult& r, const lab::LabConfig& config) {
  const bool cylinder = in_cylinder(config);
  const bool converged = cylinder ? r.deposition.converged : r.compression.converged;
  std::cout << "  packed " << r.specimen.state.particles.size() << " spheres ";
  if (cylinder)
    std::cout << "under gravity in a " << brief(2e3 * config.container.radius_m, "%g") << " mm cylinder, "
              << brief(1e3 * r.cell_height_m, "%.1f") << " mm high";
  else
    std::cout << "at " << brief(config.packing_compression.pressure_Pa / 1e3) << " kPa";
  std::cout << ": e = " << brief(r.void_ratio) << ", D_rel = " << brief(100 * r.relative_density, "%.1f")
            << "%, coordination " << brief(r.coordination) << " (mechanical " << brief(r.mechanical_coordination)
            << "), " << (cylinder ? r.deposition.steps : r.compression.steps) << " steps, " << brief(r.wall_s, "%.1f")
            << " s" << (converged ? "" : "  [NOT converged: raise packing.max_steps]") << '\n';
  if (cylinder && r.cell_height_m > config.container.height_m)
    std::cout << "  the specimen stands " << brief(1e3 * r.cell_height_m, "%.1f") << " mm high, above the "
              << brief(1e3 * config.container.height_m, "%.1f") << " mm container: fewer particles fill it\n";
  if (r.time_step_limited_by_damping)
    std::cout << "  dt " << brief(r.time_step_s) << " s: lowered below time_step_factor * dt_c by the tangential "
                 "dashpot's stability limit (strong TDAMP)\n";
  if (r.time_step_limited_by_tangential_spring)
    std::cout << "  dt " << brief(r.time_step_s) << " s: lowered below time_step_factor * dt_c by the tangential "
                 "spring's stability limit (large ShearK)\n";
  if (r.time_step_limited_by_rolling)
    std::cout << "  dt " << brief(r.time_step_s) << " s: lowered below time_step_factor * dt_c by the rolling "
                 "spring's or dashpot's stability limit (large k_roll or gamma_roll)\n";
  if (config.packing.local_damping > 0)
    std::cout << "  packing used local (non-viscous) damping " << config.packing.local_damping << '\n';
}

json specimen_for_test(const std::string& config_file, const std::string& specimen_file, const lab::LabConfig& config,
                       StagedOutputDir& out, lab::Specimen& specimen) {
  if (!specimen_file.empty()) {
    specimen = lab::load_specimen(specimen_file);
    if (specimen.species.size() != config.specimen.grains.size())
      throw InputError(specimen_file, "/species",
                       std::to_string(specimen.species.size()) + " species, but " + config_file + " defines " +
                           std::to_string(config.specimen.grains.size()) + " grain classes");
    std::cout << "  specimen " << specimen_file << ": " << specimen.state.particles.size() << " spheres\n";
    return {{"specimen_file", specimen_file}, {"provenance", specimen.provenance}};
  }
  lab::PackResult r = lab::pack_specimen(config);
  print_pack(r, config);
  json pack = pack_json(config, r);
  specimen = std::move(r.specimen);
  lab::save_specimen(out.file("specimen.json"), specimen);
  return pack;
}

}  // namespace soilunit
