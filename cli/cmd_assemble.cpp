// soilunit assemble SCENE.json [--db FILE] [--out DIR] [--threads N] [--body BODY.json] [--export lammps]
//
// A megascopic body from the library (issue 25): each region of the scene
// tiled from its soil unit's packed specimen, the whole body settled under
// gravity in its container, saved (body.json, reusable like a specimen) and
// measured (geostatic_report.hpp). Nothing is written unless the body
// reaches equilibrium: the output folder is staged (io/staged_dir.hpp).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "assembly/body.hpp"
#include "assembly/geostatic.hpp"
#include "assembly/lammps_body_deck.hpp"
#include "assembly_scene.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "core/text_format.hpp"
#include "core/version.hpp"
#include "geostatic_report.hpp"
#include "io/output.hpp"
#include "lab/specimen.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct AssembleArgs {
  std::string scene;
  std::string db = "soilunit.db";
  std::string out_dir = "out/assembly";
  std::string export_engine;  ///< "lammps": write the engine's deck instead of settling
  std::string body;           ///< a saved body.json of this scene, instead of tiling anew
  int threads = 0;
};

/// The scene's body from a body.json that `assemble` saved for it: the same
/// container (a periodic box of tiles takes the saved box's edges), the same
/// regions and species. InputError naming the body file otherwise.
assembly::Body load_saved_body(const AssembleArgs& a, calibrator::AssemblyScene& scene) {
  const lab::Specimen saved = lab::load_specimen(a.body);
  if (scene.periodic_tiles[0] > 0) {
    calibrator::set_periodic_box(scene, saved.state.domain.cell_m(0, 0), saved.state.domain.cell_m(1, 1));
    calibrator::check_revs_fit(scene);
  }
  const assembly::Container& c = scene.spec.container;
  const json& was = saved.provenance.value("container", json::object());
  const bool same_container =
      was.value("shape", "") == assembly::container_shape_name(c.shape) &&
      std::abs(was.value("radius_m", -1.0) - c.radius_m) <= 1e-12 * std::max(1.0, c.radius_m) &&
      std::abs(was.value("size_x_m", -1.0) - c.size_x_m) <= 1e-12 * std::max(1.0, c.size_x_m) &&
      std::abs(was.value("size_y_m", -1.0) - c.size_y_m) <= 1e-12 * std::max(1.0, c.size_y_m) &&
      std::abs(was.value("height_m", -1.0) - c.height_m) <= 1e-12 * std::max(1.0, c.height_m);
  if (!same_container)
    throw InputError(a.body, "/provenance/container",
                     was.dump() + " is not " + a.scene + "'s container (" + assembly::container_shape_name(c.shape) +
                         ", radius " + brief(c.radius_m) + " m, " + brief(c.size_x_m) + " x " + brief(c.size_y_m) +
                         " m, height " + brief(c.height_m) + " m): a saved body is reused with the scene that made it");
  try {
    return assembly::body_from_saved(scene.spec, saved);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.body, "/species", std::string(e.what()) + " (" + a.scene + ")");
  }
}

// A line on stderr about once a minute of a long settle (a stiff body takes
// hours): which stage, how far, and how far from the stop rule.
assembly::SettleObserver settle_progress_printer() {
  constexpr double kEvery_s = 60;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [last](const assembly::SettleProgress& p) {
    if (seconds_since(*last) < kEvery_s) return;
    *last = std::chrono::steady_clock::now();
    std::cerr << "  settling: step " << p.steps_total << ", stage " << p.stage << " of " << p.stages
              << " (contacts " << brief(p.stiffness_factor, "%.3g") << " times as stiff, step " << p.stage_result.steps
              << " of the stage): unbalanced-force ratio " << brief(p.stage_result.unbalanced_force_ratio, "%.2g")
              << ", kinetic-energy ratio " << brief(p.stage_result.kinetic_energy_ratio, "%.2g") << '\n';
  };
}

/// The body (unsettled, or as saved) as LAMMPS's deck (lammps_body_deck.hpp).
void export_lammps(const AssembleArgs& a, const calibrator::AssemblyScene& scene, const assembly::Body& body) {
  decks::EngineDeck deck;
  try {
    deck = assembly::lammps_body_deck(body, scene.spec.container, scene.spec.settle);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.scene, scene.spec.container.shape == assembly::ContainerShape::kCylinder ? "/container/shape" : "/regions",
                     std::string("cannot be run by LAMMPS: ") + e.what());
  }
  StagedOutputDir out(a.out_dir, is_lammps_body_deck_output);
  for (const decks::DeckFile& f : deck.files) {
    AtomicFile file(out.file(f.name));
    file.stream() << f.text;
    file.commit();
  }
  out.commit();
  std::cout << "wrote " << a.out_dir << ": body.data (" << body.state.particles.size()
            << " spheres), in.settle\n  run:  cd " << a.out_dir << " && mpirun -np K lmp -in in.settle\n"
            << "  then: soilunit geostatic " << a.out_dir << "/body.dump --scene " << a.scene << " --out DIR\n";
}

void run_assemble(const AssembleArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  if (a.threads > 0) omp_set_num_threads(a.threads);
  std::optional<library::Library> lib;
  if (std::filesystem::is_regular_file(a.db)) lib.emplace(a.db);
  calibrator::AssemblyScene scene = calibrator::load_assembly_scene(a.scene, lib ? &*lib : nullptr, a.db);
  std::cout << "assemble " << a.scene << ": " << scene.spec.regions.size() << " regions of "
            << scene.spec.units.size() << " soil units in a " << assembly::container_shape_name(scene.spec.container.shape)
            << '\n';
  if (a.export_engine == "lammps") {  // refused before the tiles are packed (minutes for a stiff unit)
    if (scene.spec.container.shape == assembly::ContainerShape::kCylinder)
      throw InputError(a.scene, "/container/shape",
                       "\"cylinder\" cannot be exported to LAMMPS: its zcylinder wall gives contacts another R_eff than "
                       "soilunit's (docs/physics.md section 8.3); a box or a periodic box can");
    if (scene.spec.settle.local_damping > 0)
      throw InputError(a.scene, "/settle/local_damping",
                       brief(scene.spec.settle.local_damping) + " cannot be exported to LAMMPS, which has no Cundall "
                       "local damping for granular pairs; 0 is allowed");
    if (scene.spec.settle.soft_start_stiffness < 1 && a.body.empty())
      throw InputError(a.scene, "/settle/soft_start_stiffness",
                       brief(scene.spec.settle.soft_start_stiffness) + " is soilunit's own settling stage; the LAMMPS "
                       "deck settles at the material's stiffness, so only 1 is allowed for export (or settle in "
                       "soilunit and export its body.json with --body)");
  }
  assembly::Body body;
  if (!a.body.empty()) {
    body = load_saved_body(a, scene);
    // At rest as saved: the rule applies at once, at the material's stiffness.
    scene.spec.settle.soft_start_stiffness = 1;
    scene.spec.settle.from_rest = true;
    std::cout << "body: " << body.state.particles.size() << " spheres from " << a.body << '\n';
  } else {
    calibrator::pack_tiles(scene, std::cout);
    try {
      body = assembly::build_body(scene.spec);
    } catch (const std::invalid_argument& e) {
      throw InputError(a.scene, "/regions", e.what());
    }
    std::cout << "body: " << body.state.particles.size() << " spheres (" << body.spheres_dropped
              << " dropped at region and seam boundaries)\n";
  }
  if (a.export_engine == "lammps") return export_lammps(a, scene, body);
  StagedOutputDir out(a.out_dir, is_assembly_output);
  const lab::DepositionResult settled = assembly::settle_body(body, scene.spec.settle, settle_progress_printer());
  std::cout << "settled: " << (settled.converged ? "in equilibrium" : "NOT in equilibrium") << " after "
            << settled.steps << " steps of " << brief(body.time_step_s, "%.3g") << " s (unbalanced-force ratio "
            << brief(settled.unbalanced_force_ratio, "%.2g") << ", kinetic-energy ratio "
            << brief(settled.kinetic_energy_ratio, "%.2g") << ") in " << brief(settled.wall_s, "%.1f") << " s\n";
  if (body.soft_start_steps > 0)
    std::cout << "  of which " << body.soft_start_steps << " steps of " << brief(body.soft_start_time_step_s, "%.3g")
              << " s with the contacts " << brief(scene.spec.settle.soft_start_stiffness, "%.3g")
              << " times as stiff; the stiffening stages' local damping "
              << brief(scene.spec.settle.stiffening_local_damping, "%.3g") << '\n';
  if (scene.spec.settle.local_damping > 0)
    std::cout << "  local damping " << brief(scene.spec.settle.local_damping, "%.3g")
              << (body.soft_start_steps > 0 ? " in the soft stage\n" : "\n");
  if (!settled.converged) {
    const assembly::SettleSettings& rule = scene.spec.settle;
    // Name each criterion's last value beside its key, and mark the one that
    // held the body: a body that creeps (high friction, BENCHMARKS.md
    // "Megascopic assemblies") needs other remedies than one still falling.
    auto criterion = [](const char* what, double value, const char* key, double tolerance) {
      return std::string(what) + " " + brief(value, "%.3g") + " (" + key + " " + brief(tolerance, "%g") +
             (value > tolerance ? ", above it)" : ")");
    };
    const bool soft_start = rule.soft_start_stiffness < 1;
    throw SimulationError(
        "the body did not reach equilibrium within settle.max_steps = " + std::to_string(rule.max_steps) + " (" +
        a.scene + "): at its last check " +
        criterion("the unbalanced-force ratio", settled.unbalanced_force_ratio, "settle.unbalanced_force_tolerance",
                  rule.unbalanced_force_tolerance) +
        ", " +
        criterion("the kinetic-energy ratio", settled.kinetic_energy_ratio, "settle.kinetic_energy_tolerance",
                  rule.kinetic_energy_tolerance) +
        "; raise settle.max_steps, damp it (settle.local_damping" +
        (soft_start ? ", settle.stiffening_local_damping" : "") +
        "), or, for a body that no longer moves, loosen settle.unbalanced_force_tolerance; nothing was written");
  }
  json geostatic = write_geostatic_report(body.state, assembly::particle_stress_moments_Nm(body.state),
                                         body.region_of_species, scene, out);

  json regions = json::array();
  for (std::size_t r = 0; r < scene.spec.regions.size(); ++r) {
    const assembly::RegionFill& f = scene.spec.regions[r];
    regions.push_back({{"name", f.name},
                       {"lo_m", {f.box.lo_m.x(), f.box.lo_m.y(), f.box.lo_m.z()}},
                       {"hi_m", {f.box.hi_m.x(), f.box.hi_m.y(), f.box.hi_m.z()}},
                       {"unit", scene.region_requests[r]},
                       {"soil_unit_id", scene.units[f.unit].soil_unit_id ? json(*scene.units[f.unit].soil_unit_id)
                                                                         : json(nullptr)}});
  }
  const assembly::Container& c = scene.spec.container;
  const json record = {{"scene", a.scene},
                       {"soilunit_version", soilunit::version()},
                       {"git_commit", soilunit::git_commit()},
                       {"container", {{"shape", assembly::container_shape_name(c.shape)},
                                      {"radius_m", c.radius_m},
                                      {"size_x_m", c.size_x_m},
                                      {"size_y_m", c.size_y_m},
                                      {"height_m", c.height_m}}},
                       {"regions", regions},
                       {"region_of_species", body.region_of_species},
                       {"seed", scene.seed}};
  lab::Specimen saved;
  saved.species = body.model.species;
  saved.state = body.state;
  saved.provenance = record;
  lab::save_specimen(out.file("body.json"), saved);
  json summary = record;
  if (!a.body.empty()) summary["body_from"] = a.body;
  summary["threads"] = omp_get_max_threads();
  summary["spheres_tiled"] = body.spheres_tiled;
  summary["spheres_dropped"] = body.spheres_dropped;
  if (a.body.empty()) {  // a saved body was not tiled here
    json tiles = json::array();
    for (const assembly::AssemblyUnit& u : scene.spec.units)
      tiles.push_back({{"unit", u.label},
                       {"particles", u.tile.state.particles.size()},
                       {"void_ratio", u.tile_void_ratio},
                       {"packing_converged", u.tile_packing.converged},
                       {"packing_steps", u.tile_packing.steps},
                       {"packing_max_steps", u.tile_packing_max_steps},
                       {"mean_stress_Pa", u.tile_packing.stress_Pa.trace() / 3},
                       {"target_pressure_Pa", u.config.packing_compression.pressure_Pa},
                       {"unbalanced_force_ratio", u.tile_packing.unbalanced_force_ratio}});
    summary["tiles"] = tiles;
  }
  summary["settle"] = {{"converged", settled.converged},
                       {"steps", settled.steps},
                       {"time_step_s", body.time_step_s},
                       {"soft_start_stiffness", scene.spec.settle.soft_start_stiffness},
                       {"soft_start_steps", body.soft_start_steps},
                       {"soft_start_time_step_s", body.soft_start_time_step_s},
                       {"local_damping", scene.spec.settle.local_damping},
                       {"stiffening_local_damping", scene.spec.settle.soft_start_stiffness < 1
                                                        ? json(scene.spec.settle.stiffening_local_damping)
                                                        : json(nullptr)},
                       {"unbalanced_force_ratio", settled.unbalanced_force_ratio},
                       {"kinetic_energy_ratio", settled.kinetic_energy_ratio},
                       {"wall_s", settled.wall_s}};
  summary["geostatic"] = geostatic;
  summary["wall_s"] = seconds_since(start);
  {
    AtomicFile file(out.file("summary.json"));
    file.stream() << summary.dump(2) << '\n';
    file.commit();
  }
  out.commit();
  std::cout << "  H_s " << brief(geostatic["surface_height_m"].get<double>(), "%.4f") << " m, porosity "
            << brief(geostatic["porosity"].get<double>(), "%.4f") << ", unit weight "
            << brief(geostatic["unit_weight_N_m3"].get<double>() / 1e3, "%.3f") << " kN/m3\n";
  for (const json& r : geostatic["revs"])
    std::cout << "  " << r["name"].get<std::string>() << ": depth " << brief(r["depth_m"].get<double>(), "%.3f")
              << " m, sigma_v " << brief(r["sigma_zz_Pa"].get<double>() / 1e3, "%.3f") << " kPa (overburden "
              << brief(r["overburden_Pa"].get<double>() / 1e3, "%.3f") << "), K0 " << brief(r["K0"].get<double>(), "%.3f")
              << '\n';
  std::cout << "  " << brief(seconds_since(start), "%.1f") << " s; wrote " << a.out_dir
            << ": summary.json, body.json, revs.csv, grid.csv, regions.csv, body.vtk\n";
}

}  // namespace

void register_assemble_command(CLI::App& app) {
  auto a = std::make_shared<AssembleArgs>();
  CLI::App* c = app.add_subcommand("assemble", "Build a megascopic body from soil units (regions tiled from the "
                                               "library), settle it under gravity and report its geostatic stresses");
  c->add_option("scene", a->scene, "assembly scene (JSON; see configs/README.md)")->required();
  c->add_option("--db", a->db, "library database (needed where a region names a library row)")->capture_default_str();
  c->add_option("--out", a->out_dir, "output folder")->capture_default_str();
  c->add_option("--export", a->export_engine, "write the body (unsettled, or the --body one) as this engine's deck "
                                              "into --out instead of settling it (docs/decks.md, \"Assemblies\")")
      ->check(CLI::IsMember({"lammps"}));
  c->add_option("--body", a->body, "a body.json that assemble saved for this scene: measure it (settled again from "
                                  "rest) or --export it, instead of tiling and settling anew")
      ->check(CLI::ExistingFile);
  c->add_option("--threads", a->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  c->callback([a]() { run_assemble(*a); });
}

}  // namespace soilunit
