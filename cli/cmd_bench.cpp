// `soilunit bench bed`: the reference settling-bed scene of bench/README.md,
// timed the way the peers were (settle, then time the settled bed).
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_checks.hpp"
#include "contact/relations.hpp"
#include "core/types.hpp"
#include "forces/forces.hpp"
#include "paired_ratios.hpp"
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
  bool clamp = false;
  std::vector<std::string> compile_in;  ///< kernel features compiled in unused
  bool scalar_kernel = false;           ///< the one-pair kernel even where a batched one runs
  int kernel_lanes = 8;                 ///< widest batched kernel allowed (KernelOptions::max_lanes)
  int versus_lanes = 0;                 ///< > 0: timed blocks alternate with this width (interleaved A/B)
  int versus_threads = 0;               ///< > 0: timed blocks alternate with this thread count (interleaved A/B)
  int tile = 0;                         ///< > 0: the settled bed tiled tile x tile before the timed phase
  int versus_tile = 0;                  ///< > 0: a second bed tiled so, interleaved with the first (needs tile)
  std::uint64_t reequilibrate_steps = 2000;  ///< untimed steps after tiling (the history restarts at zero)
  std::uint64_t interleave_block = 50;       ///< steps per block of an interleaved A/B (--versus-*)
};

/// High-water mark of the resident set (VmHWM of /proc/self/status) [bytes]; 0 if unknown.
double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      status >> kib;
      return kib * 1024.0;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

/// What an interleaved A/B measured: each side's particle-steps/s over the
/// run, and the quartiles of the ratios of adjacent block pairs.
struct InterleavedRates {
  std::array<double, 2> rate;
  PairedRatioQuartiles pairs;

  nlohmann::json to_json() const {
    return {{"particle_steps_per_s", rate},
            {"ratio", rate[0] / rate[1]},
            {"pair_ratio_quartiles", {pairs.q25, pairs.median, pairs.q75}},
            {"pairs", pairs.pairs}};
  }
};

/// Interleaved A/B: `blocks` blocks, even ones side A, odd ones side B, timed
/// per side, so drift of this shared machine falls on both sides alike.
/// run_block(k, w) runs block k of side w and returns its particle-steps.
template <class RunBlock>
InterleavedRates interleaved_rates(std::uint64_t blocks, RunBlock run_block) {
  using clock = std::chrono::steady_clock;
  double seconds[2] = {0, 0}, done[2] = {0, 0};
  std::vector<double> block_rate[2];
  for (std::uint64_t k = 0; k < blocks; ++k) {
    const int w = int(k % 2);
    const auto b0 = clock::now();
    const double work = double(run_block(k, w));
    const double s = std::chrono::duration<double>(clock::now() - b0).count();
    done[w] += work, seconds[w] += s;
    block_rate[w].push_back(work / s);
  }
  block_rate[0].resize(block_rate[1].size());  // an odd last block of A has no partner
  return {{done[0] / seconds[0], done[1] / seconds[1]}, paired_ratio_quartiles(block_rate[0], block_rate[1])};
}

/// Two settings of one bed that give the same bits (so the bed evolves as in
/// one run), `steps` more steps in blocks of `block` steps alternating them;
/// `use(w)` switches to setting A (0) or B (1).
template <class Use>
InterleavedRates interleaved_settings(Simulation& sim, std::uint64_t steps, std::uint64_t block, Use use) {
  const double n = double(sim.state().particles.size());
  const std::uint64_t blocks = (steps + block - 1) / block;
  const auto rate = interleaved_rates(blocks, [&](std::uint64_t k, int w) {
    const std::uint64_t now = std::min(block, steps - k * block);
    use(w);
    sim.run(now);
    return n * double(now);
  });
  use(0);
  return rate;
}

/// Two kernel widths interleaved (`--versus-lanes`).
nlohmann::json interleaved_widths(Simulation& sim, int lanes_a, int lanes_b, std::uint64_t steps,
                                  std::uint64_t block) {
  nlohmann::json out =
      interleaved_settings(sim, steps, block, [&](int w) { sim.set_kernel_max_lanes(w == 0 ? lanes_a : lanes_b); })
          .to_json();
  out["lanes"] = {lanes_a, lanes_b};
  return out;
}

/// Two thread counts interleaved (`--versus-threads`): same bits on any
/// thread count, so a fair A/B of the parallel speed-up. The force stage
/// re-plans its split at each switch (once per block, both sides alike).
nlohmann::json interleaved_threads(Simulation& sim, int threads_a, int threads_b, std::uint64_t steps,
                                   std::uint64_t block) {
  nlohmann::json out =
      interleaved_settings(sim, steps, block, [&](int w) { omp_set_num_threads(w == 0 ? threads_a : threads_b); })
          .to_json();
  out["threads"] = {threads_a, threads_b};
  return out;
}

/// Two sizes of the settled bed interleaved (`--versus-tile`): blocks of
/// `block` steps of the larger bed `a` alternate with blocks of as many
/// particle-steps of the smaller bed `b`; the ratio is the cost per
/// particle-step of b over that of a.
nlohmann::json interleaved_sizes(Simulation& a, Simulation& b, std::uint64_t steps_a, std::uint64_t block) {
  const double na = double(a.state().particles.size()), nb = double(b.state().particles.size());
  const std::uint64_t block_b =
      std::max<std::uint64_t>(1, std::uint64_t(std::llround(double(block) * na / nb)));
  const std::uint64_t blocks = 2 * ((steps_a + block - 1) / block);
  std::uint64_t done[2] = {0, 0};
  const InterleavedRates rates = interleaved_rates(blocks, [&](std::uint64_t, int w) {
    const std::uint64_t now = w == 0 ? std::min(block, steps_a - done[0]) : block_b;
    (w == 0 ? a : b).run(now);
    done[w] += now;
    return (w == 0 ? na : nb) * double(now);
  });
  nlohmann::json out = rates.to_json();
  out["particles"] = {a.state().particles.size(), b.state().particles.size()};
  out["steps"] = {done[0], done[1]};
  return out;
}

void run_bed_bench(const BedBenchArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  BedSceneOptions options;
  options.particles = args.particles;
  options.mu_rolling = args.mu_rolling;
  options.seed = args.seed;
  options.clamp_normal_force = args.clamp;
  BedScene scene = make_bed_scene(options);
  KernelOptions kernel;
  for (const std::string& feature : args.compile_in) {
    if (feature == "rolling") kernel.compiled_in.rolling = true;
    else if (feature == "capillary") kernel.compiled_in.capillary = true;
    else if (feature == "affine") kernel.affine_compiled_in = true;
  }
  const int lanes = args.scalar_kernel ? 1 : std::min(args.kernel_lanes, simd_pair_kernel_lanes());
  kernel.max_lanes = lanes;
  using clock = std::chrono::steady_clock;
  const SimModel model = scene.model;
  auto sim = std::make_unique<Simulation>(std::move(scene.model), std::move(scene.state), kernel);
  const auto t0 = clock::now();
  sim->run(args.settle_steps);
  const auto t1 = clock::now();
  double side_m = scene.box_side_m;
  double reequilibrate_s = 0;
  std::unique_ptr<Simulation> other;  // --versus-tile: the same settled bed, tiled otherwise
  if (args.versus_tile > 0) {
    other = std::make_unique<Simulation>(model, tile_bed(sim->state(), model, side_m, args.versus_tile), kernel);
    other->run(args.reequilibrate_steps);
  }
  if (args.tile > 0) {
    // The settled bed tiled, its history dropped, then re-equilibrated
    // untimed: the timed phase runs on a settled bed of tile^2 times as many
    // spheres (scripts/bench_scaling.sh does the same in LAMMPS).
    SimState tiled = tile_bed(sim->state(), model, side_m, args.tile);
    side_m *= args.tile;
    sim = std::make_unique<Simulation>(model, std::move(tiled), kernel);
    const auto r0 = clock::now();
    sim->run(args.reequilibrate_steps);
    reequilibrate_s = std::chrono::duration<double>(clock::now() - r0).count();
  }
  const auto t_timed = clock::now();
  const std::uint64_t rebuilds_before = sim->state().rebuilds;
  // Timed in ten blocks as well: the best block is the figure least spoiled by
  // a neighbour on this shared machine (A/B comparisons of one code); the
  // whole phase is what compares with the peers' loop time.
  const std::uint64_t block = std::max<std::uint64_t>(1, args.steps / 10);
  double best_block_s = 0;
  for (std::uint64_t done = 0; done < args.steps;) {
    const std::uint64_t now = std::min(block, args.steps - done);
    const auto b0 = clock::now();
    sim->run(now);
    const double s = std::chrono::duration<double>(clock::now() - b0).count() / double(now);
    best_block_s = done == 0 ? s : std::min(best_block_s, s);
    done += now;
  }
  const auto t2 = clock::now();
  const int threads = omp_get_max_threads();
  const nlohmann::json versus = args.versus_lanes > 0 ? interleaved_widths(*sim, lanes, args.versus_lanes, args.steps, args.interleave_block)
                                                      : nlohmann::json();
  const nlohmann::json versus_threads =
      args.versus_threads > 0 ? interleaved_threads(*sim, threads, args.versus_threads, args.steps, args.interleave_block) : nlohmann::json();
  const nlohmann::json versus_tile = other ? interleaved_sizes(*sim, *other, args.steps, args.interleave_block) : nlohmann::json();
  const double settle_s = std::chrono::duration<double>(t1 - t0).count();
  const double seconds = std::chrono::duration<double>(t2 - t_timed).count();
  const BedMeasurement bed = measure_bed(sim->state(), side_m);
  const double n_settle = double(args.particles);
  const double n = double(sim->state().particles.size());
  nlohmann::json out = {
      {"scene", "bed"},
      {"particles", sim->state().particles.size()},
      {"tile", args.tile},
      {"threads", threads},
      {"mu_rolling", args.mu_rolling},
      {"clamp_normal_force", args.clamp},
      {"kernel_compiled_in", args.compile_in},
      {"kernel", lanes >= 8 ? "avx512, 8 pairs per vector" : lanes >= 4 ? "avx2, 4 pairs per vector" : "scalar"},
      {"dt_s", sim->dt_s()},
      {"settle_steps", args.settle_steps},
      {"settle_seconds", settle_s},
      {"settle_particle_steps_per_s", settle_s > 0 ? n_settle * double(args.settle_steps) / settle_s : 0.0},
      {"reequilibrate_steps", args.tile > 0 ? args.reequilibrate_steps : 0},
      {"reequilibrate_seconds", reequilibrate_s},
      {"steps", args.steps},
      {"seconds", seconds},
      {"particle_steps_per_s", seconds > 0 ? n * double(args.steps) / seconds : 0.0},
      {"best_block_particle_steps_per_s", best_block_s > 0 ? n / best_block_s : 0.0},
      {"candidate_pairs_per_particle", double(sim->state().pairs.size()) / n},
      {"peak_rss_bytes", peak_resident_bytes()},
      {"rebuilds_timed", sim->state().rebuilds - rebuilds_before},
      {"surface_height_m", bed.surface_height_m},
      {"porosity", bed.porosity_bulk},
      {"porosity_bed", bed.porosity_bed},
      {"coordination", bed.coordination},
  };
  if (!versus.is_null()) out["versus"] = versus;
  if (!versus_threads.is_null()) out["versus_threads"] = versus_threads;
  if (!versus_tile.is_null()) out["versus_tile"] = versus_tile;
  if (!versus.is_null() || !versus_threads.is_null() || !versus_tile.is_null())
    out["interleave_block_steps"] = args.interleave_block;
  std::cout << out.dump() << std::endl;

}

/// Head-on impact of a free sphere on a fixed one (the report's ball drop,
/// started at contact with the 1.1 m fall speed): measured e_N against the
/// closed form, for each time-step factor. Speed against error for dt.
struct ImpactBenchArgs {
  std::vector<double> ndamp = {0.1, 0.3, 0.7};
  std::vector<double> factors = {1.0, 0.5, 0.2, 0.1, 0.05};
  bool clamp = true;
};

double impact_restitution(double factor, double ndamp, bool clamp, std::uint64_t& steps) {
  const double radius = 0.025, density = 2650.0, v0 = std::sqrt(2 * 9.81 * (1.1 - 2 * radius));
  SimModel m;
  m.source = "bench impact";
  m.species = {Species{"sphere", density, 1.724e8, 0.17}};
  PairCoefficients c;
  c.ndamp = ndamp;
  m.pair_coefficients = {c};
  m.law.clamp_normal_force = clamp;
  m.time_step_factor = factor;
  SimState s;
  s.domain.origin_m = Vec3(-1, -1, -1);
  s.domain.cell_m = Eigen::DiagonalMatrix<double, 3>(2, 2, 3);
  const double bulk = m.species[0].bulk_modulus_Pa();
  s.particles.add(0, 0, Vec3(0, 0, 0), radius, density, bulk, true);
  s.particles.add(1, 0, Vec3(0, 0, 2 * radius), radius, density, bulk, false);
  s.particles.set_velocity(1, Vec3(0, 0, -v0));
  Simulation sim(std::move(m), std::move(s));
  for (steps = 1; steps < 10000000; ++steps) {
    sim.step();
    const ParticleArrays& p = sim.state().particles;
    const Index top = p.index_of(1);
    if (p.z[top] - p.z[p.index_of(0)] > 2 * radius && p.vz[top] > 0) return p.vz[top] / v0;
  }
  return 0.0;
}

void run_impact_bench(const ImpactBenchArgs& args) {
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%6s %7s %8s %10s %10s %9s\n", "NDAMP", "factor", "steps", "e_measured", "e_exact", "error_%");
  for (double ndamp : args.ndamp) {
    const double exact = args.clamp ? contact::clamped_restitution_from_ndamp(ndamp)
                                    : contact::restitution_from_ndamp(ndamp);
    for (double factor : args.factors) {
      std::uint64_t steps = 0;
      const double e = impact_restitution(factor, ndamp, args.clamp, steps);
      const double error = 100.0 * (e / exact - 1.0);
      std::printf("%6.2f %7.3f %8llu %10.4f %10.4f %+9.2f\n", ndamp, factor, (unsigned long long)steps, e, exact,
                  error);
      rows.push_back({{"ndamp", ndamp}, {"factor", factor}, {"steps", steps}, {"e", e}, {"e_exact", exact},
                      {"error_percent", error}});
    }
  }
  std::cout << nlohmann::json{{"scene", "impact"}, {"clamp_normal_force", args.clamp}, {"rows", rows}}.dump()
            << std::endl;
}

}  // namespace

void register_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Throughput benchmarks on reference scenes");
  bench->require_subcommand(1);
  auto args = std::make_shared<BedBenchArgs>();
  CLI::App* bed = bench->add_subcommand("bed", "Settling bed of bench/README.md; last line is JSON");
  bed->add_option("--particles", args->particles, "number of spheres (box side scales as sqrt(N/20000))")
      ->check(CLI::Range(std::size_t(1), std::size_t(100000000)));
  bed->add_option("--steps", args->steps, "timed steps on the settled bed");
  bed->add_option("--settle-steps", args->settle_steps, "untimed-for-merit settling steps before the timed phase");
  bed->add_option("--threads", args->threads, "OpenMP threads (default: OMP_NUM_THREADS)")->check(CLI::Range(1, 1024));
  bed->add_option("--rolling", args->mu_rolling, "rolling friction coefficient mu_r (0: off)")
      ->check(kFinite & CLI::Range(0.0, 10.0));
  bed->add_option("--seed", args->seed, "seed of the lattice jitter and initial velocities");
  bed->add_flag("--clamp", args->clamp, "clamp the normal force at zero (the peers do not; off by default)");
  bed->add_option("--compile-in", args->compile_in,
                  "kernel features to compile in although unused (rolling, capillary, affine): what specialisation saves")
      ->delimiter(',')
      ->check(CLI::IsMember({"rolling", "capillary", "affine"}));
  bed->add_flag("--scalar-kernel", args->scalar_kernel,
                "use the one-pair kernel even where a batched kernel runs (same results; for A/B timing)");
  bed->add_option("--kernel-lanes", args->kernel_lanes,
                  "widest batched kernel to use: 8 (AVX-512), 4 (AVX2), 1 (scalar); capped by the processor "
                  "(same results; for A/B timing)")
      ->check(CLI::IsMember({1, 4, 8}));
  bed->add_option("--versus-lanes", args->versus_lanes,
                  "after the timed phase, as many steps again in blocks of --interleave-block steps alternating --kernel-lanes with this "
                  "width (1, 4, 8): an interleaved A/B whose ratio the noise of a shared machine spoils less")
      ->check(CLI::IsMember({1, 4, 8}));
  bed->add_option("--versus-threads", args->versus_threads,
                  "after the timed phase, as many steps again in blocks of --interleave-block steps alternating --threads with this thread "
                  "count: an interleaved A/B of the parallel speed-up (same bits on any thread count)")
      ->check(CLI::Range(1, 1024));
  CLI::Option* tile = bed->add_option("--tile", args->tile,
                  "tile the settled bed K x K in the periodic plane (history dropped), re-equilibrate, then time: "
                  "a settled bed of K^2 N spheres without settling it")
      ->check(CLI::Range(1, 16));
  bed->add_option("--versus-tile", args->versus_tile,
                  "after the timed phase, as many steps again of the --tile bed in blocks of --interleave-block steps, alternating with as "
                  "many particle-steps of the same settled bed tiled this many times: cost per particle-step "
                  "against N, interleaved so the machine's drift falls on both sizes")
      ->check(CLI::Range(1, 16))
      ->needs(tile);
  bed->add_option("--reequilibrate-steps", args->reequilibrate_steps,
                  "untimed steps after --tile before the timed phase (default 2000)");
  bed->add_option("--interleave-block", args->interleave_block,
                  "steps per block of the --versus-* A/Bs (default 50; longer blocks leave less of each switch's "
                  "cost, such as caches warmed by the other side, in the ratio)")
      ->check(CLI::Range(1, 1000000));
  bed->callback([args]() { run_bed_bench(*args); });

  auto impact = std::make_shared<ImpactBenchArgs>();
  CLI::App* imp = bench->add_subcommand("impact", "Restitution error of a head-on impact against the time-step factor");
  imp->add_option("--ndamp", impact->ndamp, "NDAMP values")->check(kFinite & CLI::Range(0.0, 0.99))->delimiter(',');
  imp->add_option("--factors", impact->factors, "time-step factors f in dt = f dt_c")
      ->check(kFinite & CLI::Range(1e-4, 1.0))
      ->delimiter(',');
  imp->add_flag("!--no-clamp", impact->clamp, "unclamped dashpot (compare with Eqn 2.4.5.2)");
  imp->callback([impact]() { run_impact_bench(*impact); });
}

}  // namespace soilunit
