// soilunit fullsize ID [--particles N] [--seeds S,...] [--db FILE] [--threads N]
//
// A calibrated row's parameters rerun on the full-size REV (the report's
// 100 mm x 200 mm specimen by solids volume; calibrator/full_size_check.hpp),
// stored with the row: `show` and the Markdown export list it. The last line
// printed is the record as one JSON object.
#include <omp.h>

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "existing_library.hpp"
#include "full_size_check.hpp"
#include "option_checks.hpp"

namespace soilunit {
namespace {

struct FullSizeArgs {
  std::int64_t id = 0;
  std::string db = "soilunit.db";
  std::uint64_t particles = 0;
  std::vector<std::uint64_t> seeds;
  int threads = 0;
};

void run_full_size(const FullSizeArgs& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  library::Library lib = existing_library(a.db);
  if (!lib.soil_unit(a.id))
    throw InputError(a.db, "", "no soil unit with id " + std::to_string(a.id) + " (see `soilunit query`)");
  calibrator::FullSizeOptions o;
  o.particles = a.particles, o.seeds = a.seeds;
  library::FullSizeCheckRecord c;
  try {
    c = calibrator::full_size_check(lib, a.id, o, std::cout);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.db, "", e.what());
  }
  std::cout << "full-size check " << c.id << " of soil unit " << a.id << ": " << calibrator::full_size_summary(c)
            << "\n" << nlohmann::json{{"soil_unit_id", a.id}, {"particles", c.particles}, {"phi_peak_deg", c.phi_peak_deg},
                                      {"delta_phi_peak_deg", c.delta_phi_peak_deg}, {"wall_s", c.wall_s},
                                      {"delta", c.result["delta"]}}.dump()
            << '\n';
}

}  // namespace

void register_fullsize_command(CLI::App& app) {
  auto a = std::make_shared<FullSizeArgs>();
  CLI::App* c = app.add_subcommand("fullsize", "Rerun a calibrated row on the full-size REV (the report's 100 mm x "
                                               "200 mm specimen) and store the result with it");
  c->add_option("id", a->id, "soil unit id (see `soilunit query`)")->required()->check(kRowId);
  c->add_option("--particles", a->particles, "spheres (default: the report's REV at the row's void ratio)")
      ->check(CLI::Range(std::uint64_t(10), std::uint64_t(100000000)));
  c->add_option("--seeds", a->seeds, "specimen seeds (default: the row's first verification seed)")->delimiter(',');
  c->add_option("--db", a->db, "library database")->capture_default_str();
  c->add_option("--threads", a->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  c->callback([a]() { run_full_size(*a); });
}

}  // namespace soilunit
