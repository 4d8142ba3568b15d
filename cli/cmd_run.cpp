// `soilunit run CONFIG.json [--out DIR] [--threads N]`: loads a scene, runs
// it, and writes the time series, the particle snapshots and a summary.
//
// All files of a run appear in DIR together or not at all: they are written
// into DIR/.partial-<pid> and moved into DIR only after the last step, so a
// failed run leaves DIR as it was (and a killed one only a hidden folder).
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/stopwatch.hpp"
#include "core/version.hpp"
#include "io/output.hpp"
#include "io/scene_config.hpp"
#include "io/staged_dir.hpp"
#include "measure/measure.hpp"
#include "core/text_format.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string config;
  std::string out_dir = "out";
  int threads = 0;  ///< 0: OpenMP's default (OMP_NUM_THREADS)
};

constexpr const char* kSeriesFile = "series.csv";
constexpr const char* kSummaryFile = "summary.json";
constexpr const char* kSnapshotPrefix = "particles_";

bool is_run_output(const std::string& name) {
  return name == kSeriesFile || name == kSummaryFile ||
         (name.rfind(kSnapshotPrefix, 0) == 0 && fs::path(name).extension() == ".vtk");
}

/// particles_000120.vtk; one width for the whole run so the files sort and
/// ParaView opens them as one series.
std::string snapshot_name(std::uint64_t step, std::uint64_t last_step) {
  const std::size_t width = std::max<std::size_t>(6, std::to_string(last_step).size());
  std::string digits = std::to_string(step);
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return kSnapshotPrefix + digits + ".vtk";
}

/// The next step > done at which `every` asks for output (0: never before the end).
std::uint64_t next_multiple(std::uint64_t done, std::uint64_t every, std::uint64_t end) {
  if (every == 0) return end;
  return std::min(end, (done / every + 1) * every);
}

void run_scene(const RunArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  Scene scene = load_scene(args.config);
  const RunSettings run = scene.run;
  const OutputSettings output = scene.output;
  Simulation sim(std::move(scene.model), std::move(scene.state));
  const CompiledModel& model = sim.model();
  const std::uint64_t steps = run.steps_for(sim.dt_s());

  StagedOutputDir out(args.out_dir, is_run_output);
  std::optional<SeriesCsvWriter> csv;
  if (output.csv) {
    csv.emplace(out.file(kSeriesFile), model.spec);
    csv->write_row(sim.state());
  }
  std::size_t snapshots = 0;
  auto snapshot = [&](std::uint64_t done) {
    write_vtk_snapshot(out.file(snapshot_name(done, steps)), sim.state());
    ++snapshots;
  };
  if (output.vtk) snapshot(0);

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  for (std::uint64_t done = 0; done < steps;) {
    std::uint64_t next = steps;
    if (csv) next = std::min(next, next_multiple(done, output.csv_every_steps, steps));
    if (output.vtk) next = std::min(next, next_multiple(done, output.vtk_every_steps, steps));
    sim.run(next - done);
    done = next;
    const bool last = done == steps;
    if (csv && (last || done % output.csv_every_steps == 0)) csv->write_row(sim.state());
    if (output.vtk && (last || (output.vtk_every_steps > 0 && done % output.vtk_every_steps == 0))) snapshot(done);
  }
  const double wall_s = seconds_since(start);

  const SimState& state = sim.state();
  const EnergyReport energy = kinetic_energy(state);
  const double n = static_cast<double>(state.particles.size());
  const double rate = wall_s > 0 ? n * static_cast<double>(steps) / wall_s : 0.0;
  nlohmann::json summary = {
      {"config", args.config},
      {"soilunit_version", soilunit::version()},
      {"git_commit", soilunit::git_commit()},
      {"particles", state.particles.size()},
      {"species", model.spec.species.size()},
      {"walls", model.spec.walls.size()},
      {"threads", omp_get_max_threads()},
      {"time_step_s", sim.dt_s()},
      {"critical_time_step_s", model.critical_time_step_s},
      {"steps", steps},
      {"simulated_time_s", state.time_s},
      // Non-viscous damping changes the dynamics: it travels with the results (docs/physics.md §3).
      {"local_damping", model.spec.local_damping},
      {"wall_seconds", wall_s},
      {"particle_steps_per_s", rate},
      {"final_kinetic_energy_J", energy.total_kinetic_J()},
      {"final_contacts", touching_pairs(state)},
      {"final_coordination", coordination_number(state)},
      {"rebuilds", state.rebuilds},
      {"csv_rows", csv ? csv->rows() : 0},
      {"vtk_snapshots", snapshots},
  };
  if (csv) csv->finish();
  {
    AtomicFile file(out.file(kSummaryFile));
    file.stream() << summary.dump(2) << '\n';
    file.commit();
  }
  out.commit();

  std::cout << "soilunit run " << args.config << '\n'
            << "  " << state.particles.size() << " particles, " << model.spec.species.size() << " species, "
            << model.spec.walls.size() << " walls, " << omp_get_max_threads() << " threads\n"
            << "  dt " << brief(sim.dt_s()) << " s (" << brief(sim.dt_s() / model.critical_time_step_s)
            << " of the critical step " << brief(model.critical_time_step_s) << " s), " << steps << " steps, "
            << brief(state.time_s) << " s simulated\n";
  if (model.spec.local_damping > 0)
    std::cout << "  local (non-viscous) damping " << model.spec.local_damping
              << " in force: report it with the results\n";
  std::cout << "  final: kinetic energy " << brief(energy.total_kinetic_J()) << " J, " << touching_pairs(state)
            << " contacts, coordination " << brief(coordination_number(state)) << ", " << state.rebuilds
            << " neighbor rebuilds\n"
            << "  " << brief(wall_s) << " s wall time, " << brief(rate) << " particle-steps/s\n"
            << "  wrote " << args.out_dir << ": " << (csv ? kSeriesFile : "no time series") << ", " << snapshots
            << " VTK snapshots, " << kSummaryFile << '\n';
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Run a scene file and write its results");
  run->add_option("config", args->config, "scene file (JSON; see configs/README.md)")->required();
  run->add_option("--out", args->out_dir, "output folder (created if missing)")->capture_default_str();
  run->add_option("--threads", args->threads, "OpenMP threads (default: OMP_NUM_THREADS)")
      ->check(CLI::Range(1, 1024));
  run->callback([args]() { run_scene(*args); });
}

}  // namespace soilunit
