// Cross-checks and decks for other engines (docs/decks.md):
//   soilunit crosscheck ID --engine lammps|liggghts [--np K] [--seeds 1,2,3] [--db FILE] [--work DIR] [--threads N]
//   soilunit crosscheck --config LAB.json --engine lammps|liggghts [--seeds ...] [--work DIR]
// The last line printed is one JSON object (engine, the differences, wall_s).
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_checks.hpp"
#include "core/error.hpp"
#include "existing_library.hpp"
#include "core/text_format.hpp"
#include "crosscheck.hpp"
#include "lab/lab_config.hpp"

namespace soilunit {
namespace {

struct CrosscheckArgs {
  std::int64_t id = -1;
  std::string config, db = "soilunit.db", engine = "lammps", work;
  int ranks = 1, threads = 0;
  std::vector<std::uint64_t> seeds;
};

void crosscheck(const CrosscheckArgs& a) {
  if ((a.id >= 0) == !a.config.empty())
    throw InputError("", "crosscheck", "give either a soil unit ID or --config LAB.json, not both or neither");
  if (a.threads > 0) omp_set_num_threads(a.threads);
  calibrator::CrosscheckOptions o;
  o.engine = a.engine;
  o.ranks = a.ranks;
  o.seeds = a.seeds;
  const std::string name = a.id >= 0 ? "unit_" + std::to_string(a.id) : std::filesystem::path(a.config).stem().string();
  o.work_dir = a.work.empty() ? std::filesystem::path("crosscheck_" + name + "_" + a.engine) : std::filesystem::path(a.work);
  calibrator::CrosscheckOutcome out;
  if (a.id >= 0) {
    library::Library lib = existing_library(a.db);
    out = calibrator::crosscheck_soil_unit(lib, a.id, o, std::cout);
  } else {
    std::cout << "soilunit crosscheck: " << a.config << " in " << a.engine << "\n";
    out = calibrator::crosscheck_lab(lab::load_lab_config(a.config), o, std::cout);
  }
  out.result["threads"] = omp_get_max_threads();
  out.result["work_dir"] = o.work_dir.string();
  std::cout << "  " << out.engine_version << ": dphi_peak " << brief(out.delta_phi_peak_deg, "%+.2f") << " deg, dphi_cv "
            << brief(out.delta_phi_cv_deg, "%+.2f") << " deg, de0 " << brief(out.delta_e0, "%+.4f") << "; "
            << brief(out.engine_wall_s, "%.1f") << " s in " << a.engine << ", " << brief(out.soilunit_wall_s, "%.1f")
            << " s in soilunit; decks and logs in " << o.work_dir.string() << "\n";
  std::cout << out.result.dump() << std::endl;
}

}  // namespace

void register_crosscheck_command(CLI::App& app) {
  auto a = std::make_shared<CrosscheckArgs>();
  CLI::App* c = app.add_subcommand("crosscheck", "Run a soil unit's triaxial test in another engine and store the differences");
  c->add_option("id", a->id, "soil unit id (see `soilunit query`)")->check(kRowId);
  c->add_option("--config", a->config, "a lab config instead of a soil unit (nothing is stored)");
  c->add_option("--engine", a->engine, "the other engine")->check(CLI::IsMember({"lammps", "liggghts"}))->capture_default_str();
  c->add_option("--np", a->ranks, "MPI ranks of the engine (mpirun -np K)")->check(CLI::Range(1, 4096));
  c->add_option("--seeds", a->seeds, "specimen seeds (default: the row's verification seeds)")->delimiter(',');
  c->add_option("--db", a->db, "library database")->capture_default_str();
  c->add_option("--work", a->work, "folder for the decks and engine logs (default: crosscheck_unit_<ID>_<engine>, or crosscheck_<config>_<engine>)");
  c->add_option("--threads", a->threads, "OpenMP threads of soilunit's own runs")->check(CLI::Range(1, 1024));
  c->callback([a]() { crosscheck(*a); });
}

}  // namespace soilunit
