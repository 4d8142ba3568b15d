// Speed-against-error study of the periodic triaxial programme:
//   soilunit study CONFIG --sweep particles=500,1000,rate=5e-4,2e-3,dt_factor=0.2,0.4,damping=0
//                  [--design oat|full] [--seeds 1,2,3] [--out DIR] [--threads N]
// Writes runs.csv (one line per setting and seed), study.csv (per setting:
// means, errors against the finest setting, wall time) and study.json (the
// same plus the noise floor), all together or not at all.
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/output.hpp"
#include "io/staged_dir.hpp"
#include "lab/study.hpp"
#include "core/text_format.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct StudyArgs {
  std::string config;
  std::vector<std::string> sweep;
  std::string design = "oat";
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  std::string out_dir = "out/study";
  int threads = 0;
};

std::string setting_label(const lab::StudySetting& s) {
  return "N " + std::to_string(s.particles) + ", I " + brief(s.inertial_number, "%.3g") + ", dt " +
         brief(s.time_step_factor, "%.3g") + ", damping " + brief(s.local_damping, "%.3g");
}

void write_runs(const std::filesystem::path& path, const std::vector<lab::StudyRun>& runs,
                const std::vector<double>& confining_Pa) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "particles,inertial_number,time_step_factor,local_damping,seed,stable,phi_peak_deg,phi_cv_deg,e0";
  for (double s : confining_Pa) out << ",q_peak_" << brief(s, "%.0f") << "Pa_Pa";
  out << ",max_inertial_number,steps,pack_wall_s,test_wall_s,wall_s\n";
  out.precision(10);
  for (const lab::StudyRun& r : runs) {
    out << r.setting.particles << ',' << r.setting.inertial_number << ',' << r.setting.time_step_factor << ','
        << r.setting.local_damping << ',' << r.seed << ',' << (r.stable ? 1 : 0) << ',' << r.phi_peak_deg << ','
        << r.phi_cv_deg << ',' << r.e0;
    for (std::size_t k = 0; k < confining_Pa.size(); ++k) out << ',' << (k < r.q_peak_Pa.size() ? r.q_peak_Pa[k] : 0.0);
    out << ',' << r.max_inertial_number << ',' << r.steps << ',' << r.pack_wall_s << ',' << r.test_wall_s << ','
        << r.pack_wall_s + r.test_wall_s << '\n';
  }
  file.commit();
}

void write_rows(const std::filesystem::path& path, const lab::StudySummary& summary) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "particles,inertial_number,time_step_factor,local_damping,seeds,unstable,phi_peak_deg,phi_cv_deg,e0,"
         "q_peak_Pa,wall_s,error_phi_peak_deg,error_phi_cv_deg,error_e0,error_q_peak_pct,max_inertial_number,"
         "noise_phi_peak_deg,noise_phi_cv_deg,noise_e0,noise_q_peak_pct\n";
  out.precision(10);
  for (const lab::StudyRow& r : summary.rows)
    out << r.setting.particles << ',' << r.setting.inertial_number << ',' << r.setting.time_step_factor << ','
        << r.setting.local_damping << ',' << r.seeds << ',' << r.unstable << ',' << r.phi_peak_deg << ','
        << r.phi_cv_deg << ',' << r.e0 << ',' << r.q_peak_Pa << ',' << r.wall_s << ',' << r.error_phi_peak_deg
        << ',' << r.error_phi_cv_deg << ',' << r.error_e0 << ',' << r.error_q_peak_pct << ','
        << r.max_inertial_number << ',' << summary.noise.phi_peak_deg << ',' << summary.noise.phi_cv_deg << ','
        << summary.noise.e0 << ',' << summary.noise.q_peak_pct << '\n';
  file.commit();
}

json summary_json(const StudyArgs& args, const lab::StudySummary& summary) {
  json rows = json::array();
  for (const lab::StudyRow& r : summary.rows)
    rows.push_back({{"particles", r.setting.particles},
                    {"inertial_number", r.setting.inertial_number},
                    {"time_step_factor", r.setting.time_step_factor},
                    {"local_damping", r.setting.local_damping},
                    {"seeds", r.seeds},
                    {"unstable", r.unstable},
                    {"phi_peak_deg", r.phi_peak_deg},
                    {"phi_cv_deg", r.phi_cv_deg},
                    {"e0", r.e0},
                    {"q_peak_Pa", r.q_peak_Pa},
                    {"wall_s", r.wall_s},
                    {"error_phi_peak_deg", r.error_phi_peak_deg},
                    {"error_phi_cv_deg", r.error_phi_cv_deg},
                    {"error_e0", r.error_e0},
                    {"error_q_peak_pct", r.error_q_peak_pct},
                    {"max_inertial_number", r.max_inertial_number}});
  return {{"config", args.config},
          {"soilunit_version", soilunit::version()},
          {"git_commit", soilunit::git_commit()},
          {"design", args.design},
          {"seeds", args.seeds},
          {"threads", omp_get_max_threads()},
          {"reference", "rows[0]: the finest setting (most particles, slowest rate, smallest dt factor, least damping)"},
          {"noise_floor",
           {{"seeds", summary.noise.seeds},
            {"phi_peak_deg", summary.noise.phi_peak_deg},
            {"phi_cv_deg", summary.noise.phi_cv_deg},
            {"e0", summary.noise.e0},
            {"q_peak_pct", summary.noise.q_peak_pct}}},
          {"rows", rows}};
}

void print_table(const lab::StudySummary& summary) {
  std::printf("  %-44s %6s %7s %7s %6s %8s %7s %7s %7s\n", "setting", "seeds", "phi_pk", "err", "e0", "err_e0",
              "err_q%", "wall_s", "I_max");
  for (const lab::StudyRow& r : summary.rows)
    std::printf("  %-44s %4d%s %7.2f %7.2f %6.3f %8.4f %7.1f %7.1f %7.1e\n", setting_label(r.setting).c_str(),
                r.seeds, r.unstable ? "!" : " ", r.phi_peak_deg, r.error_phi_peak_deg, r.e0, r.error_e0,
                r.error_q_peak_pct, r.wall_s, r.max_inertial_number);
  std::printf("  noise floor (std over %d seeds at the finest setting): phi_peak %.2f deg, phi_cv %.2f deg, "
              "e0 %.4f, q_peak %.1f%%\n",
              summary.noise.seeds, summary.noise.phi_peak_deg, summary.noise.phi_cv_deg, summary.noise.e0,
              summary.noise.q_peak_pct);
}

void run_study(const StudyArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  const lab::LabConfig config = lab::load_lab_config(args.config);
  if (args.design != "oat" && args.design != "full")
    throw InputError("--design", "", "\"" + args.design + "\" is not a design; allowed: oat, full");
  if (args.seeds.empty()) throw InputError("--seeds", "", "give at least one seed");
  const lab::StudySweep sweep = lab::complete_sweep(lab::parse_sweep(args.sweep), config);
  const std::vector<lab::StudySetting> settings =
      lab::study_settings(sweep, args.design == "full" ? lab::StudyDesign::kFull : lab::StudyDesign::kOneAtATime);
  StagedOutputDir out(args.out_dir, [](const std::string& name) {
    return name == "runs.csv" || name == "study.csv" || name == "study.json";
  });
  std::cout << "soilunit study " << args.config << ": " << settings.size() << " settings x " << args.seeds.size()
            << " seeds, " << config.confining_Pa.size() << " confinements (" << omp_get_max_threads()
            << " threads)" << std::endl;

  lab::PackCache cache;  // a rate change reuses the packed specimens (a few MB at most)
  std::vector<lab::StudyRun> runs;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    for (std::uint64_t seed : args.seeds) {
      const lab::StudyRun r = lab::run_study_point(config, settings[i], seed, &cache);
      runs.push_back(r);
      std::cout << "  [" << i + 1 << "/" << settings.size() << "] " << setting_label(r.setting) << ", seed " << seed
                << ": ";
      if (r.stable)
        std::cout << "phi_peak " << brief(r.phi_peak_deg, "%.2f") << " deg, phi_cv " << brief(r.phi_cv_deg, "%.2f")
                  << " deg, e0 " << brief(r.e0) << ", " << brief(r.pack_wall_s + r.test_wall_s, "%.1f") << " s";
      else
        std::cout << "UNSTABLE: " << r.error;
      std::cout << std::endl;
    }
  }
  const lab::StudySummary summary = lab::summarise_study(settings, runs);
  write_runs(out.file("runs.csv"), runs, config.confining_Pa);
  write_rows(out.file("study.csv"), summary);
  {
    AtomicFile file(out.file("study.json"));
    file.stream() << summary_json(args, summary).dump(2) << '\n';
    file.commit();
  }
  out.commit();
  print_table(summary);
  std::cout << "  wrote " << args.out_dir << ": runs.csv, study.csv, study.json (plot: python3 scripts/plot_study.py "
            << args.out_dir << ")\n";
}

}  // namespace

void register_study_command(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand("study", "Speed-against-error study of the periodic triaxial test");
  cmd->add_option("config", args->config, "lab-test config (JSON; see configs/README.md)")->required();
  cmd->add_option("--sweep", args->sweep,
                  "knob values: particles=N,...,rate=I,...,dt_factor=f,...,damping=d,... (rate: shearing inertial "
                  "number; damping: test-stage local damping; unlisted knobs keep the config's value)");
  cmd->add_option("--design", args->design, "oat: each knob varied alone from the finest setting; full: all combinations")
      ->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "seeds run at every setting (the finest one's spread is the noise floor)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--threads", args->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  cmd->callback([args]() { run_study(*args); });
}

}  // namespace soilunit
