// soilunit shear CONFIG [--normal 54.5e3,109e3] [--specimen FILE] [--out DIR] [--threads N]
//
// Direct shear tests (ASTM D3080, report Sec. 3.2) on one specimen deposited
// under gravity in the box, one test per normal stress, and the Mohr–Coulomb
// envelope over them. Files appear in DIR all together or not at all.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_checks.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "core/version.hpp"
#include "io/output.hpp"
#include "io/staged_dir.hpp"
#include "lab_report.hpp"
#include "core/text_format.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct ShearArgs {
  std::string config;
  std::string out_dir = "out/shear";
  std::string specimen;
  std::vector<double> normal_Pa;
  int threads = 0;
};

void write_curve(const std::filesystem::path& path, const lab::DirectShearTest& t) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "displacement_m,shear_stress_Pa,shear_stress_lower_Pa,normal_stress_Pa,vertical_displacement_m,void_ratio,"
         "coordination,kinetic_energy_ratio,unbalanced_force_ratio,capillary_suction_Pa\n";
  out.precision(17);
  for (const lab::ShearPoint& p : t.curve)
    out << p.displacement_m << ',' << p.shear_stress_Pa << ',' << p.shear_stress_lower_Pa << ',' << p.normal_stress_Pa
        << ',' << p.vertical_displacement_m << ',' << p.void_ratio << ',' << p.coordination << ','
        << p.kinetic_energy_ratio << ',' << p.unbalanced_force_ratio << ',' << p.capillary_suction_Pa << '\n';
  file.commit();
}

void run_shear(const ShearArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  const auto start = std::chrono::steady_clock::now();
  lab::LabConfig config = lab::load_lab_config(args.config);
  if (!config.has_direct_shear)
    throw InputError(args.config, "/direct_shear",
                     "missing: `soilunit shear` needs a \"direct_shear\" section (a config with \"triaxial\" runs "
                     "with `soilunit triaxial`)");
  if (!args.normal_Pa.empty()) config.normal_stress_Pa = args.normal_Pa;
  StagedOutputDir out(args.out_dir, is_lab_output);
  std::cout << "soilunit shear " << args.config << " (split cylindrical box, " << omp_get_max_threads()
            << " threads)\n";

  lab::Specimen specimen;
  const json pack = specimen_for_test(args.config, args.specimen, config, out, specimen);

  std::vector<double> sigma, tau_p95, tau_max, tau_final;
  double suction_sum_Pa = 0;
  json tests = json::array();
  for (double sigma_n : config.normal_stress_Pa) {
    const lab::DirectShearTest t = lab::run_direct_shear(config, specimen, sigma_n);
    const std::string label = kpa_label(sigma_n);
    write_curve(out.file("curve_" + label + ".csv"), t);
    sigma.push_back(sigma_n), tau_p95.push_back(t.tau_p95_Pa), tau_max.push_back(t.tau_max_Pa);
    tau_final.push_back(t.tau_final_Pa);
    suction_sum_Pa += t.capillary_suction_Pa;
    tests.push_back({{"normal_stress_Pa", sigma_n},
                     {"curve_file", "curve_" + label + ".csv"},
                     {"tau_peak_Pa", t.tau_p95_Pa},
                     {"tau_max_Pa", t.tau_max_Pa},
                     {"tau_final_Pa", t.tau_final_Pa},
                     {"displacement_at_max_m", t.displacement_at_max_m},
                     {"e0", t.void_ratio0},
                     {"D_rel0", lab::relative_density(t.void_ratio0, config.bounds)},
                     {"specimen_height_m", t.specimen_height_m},
                     {"split_height_m", t.split_height_m},
                     {"shear_speed_m_s", t.shear_speed_m_s},
                     {"max_displacement_m", t.max_displacement_m},
                     {"time_step_s", t.time_step_s},
                     {"loading", {{"converged", t.loading_converged}, {"steps", t.loading_steps},
                                  {"wall_s", t.loading_wall_s}}},
                     {"escaped_spheres", t.escaped_spheres},
                     {"capillary_suction_Pa", t.capillary_suction_Pa},
                     {"shear_steps", t.shear_steps},
                     {"shear_wall_s", t.shear_wall_s}});
    std::cout << "  " << label << ": e0 " << brief(t.void_ratio0) << ", tau_peak (p95) " << brief(t.tau_p95_Pa / 1e3)
              << " kPa, tau_max " << brief(t.tau_max_Pa / 1e3) << " kPa at " << brief(1e3 * t.displacement_at_max_m)
              << " mm, tau_final " << brief(t.tau_final_Pa / 1e3) << " kPa; loading " << brief(t.loading_wall_s, "%.1f")
              << " s" << (t.loading_converged ? "" : " [NOT converged]") << ", shear " << brief(t.shear_wall_s, "%.1f")
              << " s" << (t.escaped_spheres ? ", " + std::to_string(t.escaped_spheres) + " SPHERES ESCAPED the box" : "")
              << "\n";
  }
  const lab::MohrCoulombFit peak = lab::fit_mohr_coulomb(sigma, tau_p95);
  const lab::MohrCoulombFit peak_max = lab::fit_mohr_coulomb(sigma, tau_max);
  const lab::MohrCoulombFit ultimate = lab::fit_mohr_coulomb(sigma, tau_final);
  // The bridges' apparent cohesion by Bishop's effective stress (measure.hpp):
  // their mean suction over the tests times tan(phi) of the envelope.
  const double suction_Pa = suction_sum_Pa / double(config.normal_stress_Pa.size());
  const double capillary_cohesion_Pa = suction_Pa * std::tan(peak.phi_deg * kPi / 180);
  const double wall_s = seconds_since(start);
  auto fit_json = [](const lab::MohrCoulombFit& f) {
    return json{{"phi_deg", f.phi_deg}, {"cohesion_Pa", f.cohesion_Pa}, {"r_squared", f.r_squared}};
  };
  const json summary = {{"config", args.config},
                        {"soilunit_version", soilunit::version()},
                        {"git_commit", soilunit::git_commit()},
                        {"test", "direct_shear"},
                        {"threads", omp_get_max_threads()},
                        {"phi_peak_deg", peak.phi_deg},
                        {"cohesion_Pa", peak.cohesion_Pa},
                        {"peak_definition", "95th percentile of the recorded shear stress (report Sec. 3.2.4); "
                                            "envelope: least squares tau = c + sigma tan(phi)"},
                        {"capillary_suction_Pa", suction_Pa},
                        {"capillary_cohesion_Pa", capillary_cohesion_Pa},
                        {"envelope_peak", fit_json(peak)},
                        {"envelope_max", fit_json(peak_max)},
                        {"envelope_final", fit_json(ultimate)},
                        {"local_damping", config.test.local_damping},
                        {"packing", pack},
                        {"tests", tests},
                        {"wall_s", wall_s}};
  {
    AtomicFile file(out.file("summary.json"));
    file.stream() << summary.dump(2) << '\n';
    file.commit();
  }
  out.commit();
  std::cout << "  Mohr-Coulomb (peak, p95): phi " << brief(peak.phi_deg, "%.1f") << " deg, c "
            << brief(peak.cohesion_Pa / 1e3, "%.2f") << " kPa (R^2 " << brief(peak.r_squared, "%.3f")
            << "); final: phi " << brief(ultimate.phi_deg, "%.1f") << " deg"
            << (suction_Pa > 0 ? "; capillary suction " + brief(suction_Pa) + " Pa, cohesion (Bishop) " +
                                     brief(capillary_cohesion_Pa) + " Pa"
                               : std::string())
            << "\n"
            << "  " << brief(wall_s, "%.1f") << " s; wrote " << args.out_dir << ": summary.json, curve_*.csv"
            << (args.specimen.empty() ? ", specimen.json" : "") << '\n';
}

}  // namespace

void register_shear_command(CLI::App& app) {
  auto args = std::make_shared<ShearArgs>();
  CLI::App* cmd = app.add_subcommand("shear", "Direct shear tests in a split cylindrical box (ASTM D3080)");
  cmd->add_option("config", args->config, "lab-test config with a \"direct_shear\" section (configs/README.md)")
      ->required();
  cmd->add_option("--normal", args->normal_Pa, "normal stresses [Pa], comma separated")
      ->delimiter(',')
      ->check(kFinite & CLI::PositiveNumber);
  cmd->add_option("--specimen", args->specimen, "a specimen.json from `soilunit pack` (default: deposit one)");
  cmd->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--threads", args->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  cmd->callback([args]() { run_shear(*args); });
}

}  // namespace soilunit
