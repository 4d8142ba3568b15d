// `soilunit bench bed`: the reference settling-bed scene of ../shared/bench,
// timed the way the peers were (settle, then time the settled bed).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "scenes/bed_scene.hpp"

namespace soilunit {
namespace {

struct BedBenchArgs {
  std::size_t particles = 20000;
  std::uint64_t steps = 5000;
  std::uint64_t settle_steps = 40000;
  int threads = 0;
  double mu_rolling = 0.0;
  std::uint64_t seed = 12345;
};

void run_bed_bench(const BedBenchArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  BedSceneOptions options;
  options.particles = args.particles;
  options.mu_rolling = args.mu_rolling;
  options.seed = args.seed;
  BedScene scene = make_bed_scene(options);
  using clock = std::chrono::steady_clock;
  Simulation sim(std::move(scene.model), std::move(scene.state));
  const auto t0 = clock::now();
  sim.run(args.settle_steps);
  const auto t1 = clock::now();
  const std::uint64_t rebuilds_before = sim.state().rebuilds;
  sim.run(args.steps);
  const auto t2 = clock::now();
  const double settle_s = std::chrono::duration<double>(t1 - t0).count();
  const double seconds = std::chrono::duration<double>(t2 - t1).count();
  const BedMeasurement bed = measure_bed(sim.state(), scene.box_side_m);
  const double n = double(args.particles);
  nlohmann::json out = {
      {"scene", "bed"},
      {"particles", args.particles},
      {"threads", omp_get_max_threads()},
      {"mu_rolling", args.mu_rolling},
      {"dt_s", sim.dt_s()},
      {"settle_steps", args.settle_steps},
      {"settle_seconds", settle_s},
      {"settle_particle_steps_per_s", settle_s > 0 ? n * double(args.settle_steps) / settle_s : 0.0},
      {"steps", args.steps},
      {"seconds", seconds},
      {"particle_steps_per_s", seconds > 0 ? n * double(args.steps) / seconds : 0.0},
      {"rebuilds_timed", sim.state().rebuilds - rebuilds_before},
      {"surface_height_m", bed.surface_height_m},
      {"porosity", bed.porosity_bulk},
      {"porosity_bed", bed.porosity_bed},
      {"coordination", bed.coordination},
  };
  std::cout << out.dump() << std::endl;

}

}  // namespace

void register_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Throughput benchmarks on reference scenes");
  bench->require_subcommand(1);
  auto args = std::make_shared<BedBenchArgs>();
  CLI::App* bed = bench->add_subcommand("bed", "Settling bed of ../shared/bench/README.md; last line is JSON");
  bed->add_option("--particles", args->particles, "number of spheres (box side scales as sqrt(N/20000))")
      ->check(CLI::Range(std::size_t(1), std::size_t(100000000)));
  bed->add_option("--steps", args->steps, "timed steps on the settled bed");
  bed->add_option("--settle-steps", args->settle_steps, "untimed-for-merit settling steps before the timed phase");
  bed->add_option("--threads", args->threads, "OpenMP threads (default: OMP_NUM_THREADS)")->check(CLI::Range(1, 1024));
  bed->add_option("--rolling", args->mu_rolling, "rolling friction coefficient mu_r (0: off)")
      ->check(CLI::Range(0.0, 10.0));
  bed->add_option("--seed", args->seed, "seed of the lattice jitter and initial velocities");
  bed->callback([args]() { run_bed_bench(*args); });
}

}  // namespace soilunit
