// Laboratory-test commands (the direct shear test is in cmd_shear.cpp):
//   soilunit pack CONFIG [--out DIR] [--threads N]
//   soilunit triaxial CONFIG [--confining 70e3,140e3] [--specimen FILE] [--out DIR] [--threads N]
//     (periodic cell or membrane, as the config's triaxial.apparatus says)
// Files appear in DIR all together or not at all (io/staged_dir.hpp).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_checks.hpp"
#include "core/stopwatch.hpp"
#include "core/version.hpp"
#include "io/json_reader.hpp"
#include "io/output.hpp"
#include "io/staged_dir.hpp"
#include "lab/lab_program.hpp"
#include "lab_report.hpp"
#include "core/text_format.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct LabArgs {
  std::string config;
  std::string out_dir;
  std::string specimen;
  std::vector<double> confining_Pa;
  int threads = 0;
};

void write_curve(const std::filesystem::path& path, const lab::TriaxialRun& run) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "axial_strain,q_Pa,p_Pa,volumetric_strain,void_ratio,coordination,mechanical_coordination,"
         "kinetic_energy_ratio,inertial_number,sigma_axial_Pa,sigma_lateral_Pa,unbalanced_force_ratio\n";
  out.precision(17);
  for (const lab::TriaxialPoint& p : run.curve)
    out << p.axial_strain << ',' << p.q_Pa << ',' << p.p_Pa << ',' << p.volumetric_strain << ',' << p.void_ratio
        << ',' << p.coordination << ',' << p.mechanical_coordination << ',' << p.kinetic_energy_ratio << ','
        << p.inertial_number << ',' << p.sigma_axial_Pa << ',' << p.sigma_lateral_Pa << ','
        << p.unbalanced_force_ratio << '\n';
  file.commit();
}

/// The barrel: each membrane ring's height and mean radius after
/// consolidation and at the end of shearing.
void write_barrel(const std::filesystem::path& path, const lab::MembraneTriaxialTest& m) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "ring,z_consolidated_m,radius_consolidated_m,z_final_m,radius_final_m\n";
  out.precision(17);
  for (std::size_t k = 0; k < m.profile_final.size(); ++k)
    out << k << ',' << m.profile_consolidated[k].z_m << ',' << m.profile_consolidated[k].radius_m << ','
        << m.profile_final[k].z_m << ',' << m.profile_final[k].radius_m << '\n';
  file.commit();
}

/// Largest radial strain of a ring from consolidation to the end of shearing.
double barrel_bulge(const lab::MembraneTriaxialTest& m) {
  double largest = 0;
  for (std::size_t k = 0; k < m.profile_final.size(); ++k)
    largest = std::max(largest, m.profile_final[k].radius_m / m.profile_consolidated[k].radius_m - 1);
  return largest;
}

json membrane_json(const lab::MembraneTriaxialTest& m, const std::string& label) {
  return {{"mould_pressure_Pa", m.mould_pressure_Pa},
          {"mould", compression_json(m.mould)},
          {"specimen_spheres", m.specimen_spheres},
          {"membrane_spheres", m.membrane_spheres},
          {"specimen_radius_m", m.specimen_radius_m},
          {"specimen_height_m", m.specimen_height_m},
          {"sheet_stiffness_N_m", m.sheet_stiffness_N_m},
          {"barrel_bulge", barrel_bulge(m)},
          {"max_plate_force_mismatch", m.max_plate_force_mismatch},
          {"final_lateral_over_cell_pressure", m.run.curve.back().sigma_lateral_Pa / m.confining_Pa},
          {"slack_lateral_ratio", m.slack_lateral_ratio},
          {"barrel_file", "barrel_" + label + ".csv"},
          {"vtk_files", {"membrane_" + label + "_consolidated.vtk", "membrane_" + label + "_final.vtk"}}};
}

void run_pack(const LabArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  const lab::LabConfig config = lab::load_lab_config(args.config);
  StagedOutputDir out(args.out_dir, is_lab_output);
  std::cout << "soilunit pack " << args.config << " (" << omp_get_max_threads() << " threads)\n";
  const lab::PackResult r = lab::pack_specimen(config);
  lab::save_specimen(out.file("specimen.json"), r.specimen);
  {
    AtomicFile file(out.file("pack_summary.json"));
    file.stream() << pack_json(config, r).dump(2) << '\n';
    file.commit();
  }
  out.commit();
  print_pack(r, config);
  std::cout << "  wrote " << args.out_dir << ": specimen.json, pack_summary.json\n";
}

void run_triaxial_command(const LabArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  const auto start = std::chrono::steady_clock::now();
  lab::LabConfig config = lab::load_lab_config(args.config);
  if (!config.has_triaxial)
    throw InputError(args.config, "/triaxial",
                     "missing: `soilunit triaxial` needs a \"triaxial\" section (a config with \"direct_shear\" "
                     "runs with `soilunit shear`)");
  if (!args.confining_Pa.empty()) config.confining_Pa = args.confining_Pa;
  StagedOutputDir out(args.out_dir, is_lab_output);
  const bool membrane = config.apparatus == lab::TriaxialApparatus::kMembrane;
  std::cout << "soilunit triaxial " << args.config << " (" << (membrane ? "plates and membrane" : "periodic cell")
            << ", " << omp_get_max_threads() << " threads)\n";

  lab::Specimen specimen;
  const json pack = specimen_for_test(args.config, args.specimen, config, out, specimen);

  std::vector<lab::TestProperties> properties;
  json tests = json::array(), q_peak = json::object(), q_ult = json::object(), strain_peak = json::object(),
       e0 = json::object(), d0 = json::object();
  for (double sigma3 : config.confining_Pa) {
    const lab::TriaxialTest t = lab::run_triaxial(config, specimen, sigma3);
    const lab::TestProperties& p = t.properties;
    properties.push_back(p);
    const std::string label = kpa_label(sigma3);
    write_curve(out.file("curve_" + label + ".csv"), t.run);
    const std::string key = brief(sigma3, "%.0f");
    q_peak[key] = p.q_peak_Pa, q_ult[key] = p.q_ultimate_Pa, strain_peak[key] = p.strain_at_peak;
    e0[key] = t.void_ratio0, d0[key] = t.relative_density0;
    json membrane_record;
    if (t.membrane) {
      write_barrel(out.file("barrel_" + label + ".csv"), *t.membrane);
      write_vtk_snapshot(out.file("membrane_" + label + "_consolidated.vtk"), t.membrane->consolidated_state);
      write_vtk_snapshot(out.file("membrane_" + label + "_final.vtk"), t.membrane->final_state);
      membrane_record = membrane_json(*t.membrane, label);
      std::cout << "  " << label << ": " << t.membrane->specimen_spheres << " grains in a membrane of "
                << t.membrane->membrane_spheres << " spheres (E t = " << brief(t.membrane->sheet_stiffness_N_m)
                << " N/m), barrel bulge " << brief(100 * barrel_bulge(*t.membrane), "%.1f") << "%\n";
    }
    tests.push_back({{"confining_Pa", sigma3},
                     {"curve_file", "curve_" + label + ".csv"},
                     {"e0", t.void_ratio0},
                     {"D_rel0", t.relative_density0},
                     {"q_peak_Pa", p.q_peak_Pa},
                     {"q_ultimate_Pa", p.q_ultimate_Pa},
                     {"sigma1_peak_Pa", p.sigma1_peak_Pa},
                     {"sigma3_peak_Pa", p.sigma3_peak_Pa},
                     {"strain_at_peak", p.strain_at_peak},
                     {"phi_secant_deg", p.phi_secant_deg},
                     {"phi_cv_deg", p.phi_cv_deg},
                     {"psi_max_deg", p.psi_max_deg},
                     {"max_inertial_number", p.max_inertial_number},
                     {"max_kinetic_energy_ratio", p.max_kinetic_energy_ratio},
                     {"axial_strain_rate_1_s", t.run.axial_strain_rate_1_s},
                     {"time_step_s", t.time_step_s},
                     {"consolidation", compression_json(t.consolidation)},
                     {"shear_steps", t.run.steps},
                     {"shear_wall_s", t.run.wall_s}});
    if (t.membrane) tests.back()["membrane"] = membrane_record;
    std::cout << "  " << label << ": e0 " << brief(t.void_ratio0) << ", q_peak " << brief(p.q_peak_Pa / 1e3)
              << " kPa at " << brief(100 * p.strain_at_peak, "%.1f") << "%, q_ult " << brief(p.q_ultimate_Pa / 1e3)
              << " kPa, phi_secant " << brief(p.phi_secant_deg, "%.1f") << " deg, phi_cv "
              << brief(p.phi_cv_deg, "%.1f") << " deg, psi_max " << brief(p.psi_max_deg, "%.1f")
              << " deg; consolidation " << brief(t.consolidation.wall_s, "%.1f") << " s, shear "
              << brief(t.run.wall_s, "%.1f") << " s, I_max " << brief(p.max_inertial_number, "%.2g") << '\n';
  }
  const lab::CombinedProperties c = lab::combine(properties);
  const double wall_s = seconds_since(start);
  const json summary = {{"config", args.config},
                        {"soilunit_version", soilunit::version()},
                        {"git_commit", soilunit::git_commit()},
                        {"test", lab::triaxial_test_name(config.apparatus)},
                        {"apparatus", lab::apparatus_name(config.apparatus)},
                        {"threads", omp_get_max_threads()},
                        {"q_peak_Pa", q_peak},
                        {"q_ultimate_Pa", q_ult},
                        {"strain_at_peak", strain_peak},
                        {"e0", e0},
                        {"D_rel0", d0},
                        {"phi_peak_deg", c.phi_peak_deg},
                        {"phi_peak_method", properties.size() > 1 ? "K_f line (Eqn 3.4.4.1)" : "secant at peak"},
                        {"kf_intercept_Pa", c.kf_intercept_Pa},
                        {"cohesion_Pa", c.cohesion_Pa},
                        {"phi_secant_deg", c.phi_secant_deg},
                        {"phi_cv_deg", c.phi_cv_deg},
                        {"psi_max_deg", c.psi_max_deg},
                        {"bolton_phi_peak_deg", c.bolton_phi_peak_deg},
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
  std::cout << "  phi_peak " << brief(c.phi_peak_deg, "%.1f") << " deg ("
            << (properties.size() > 1 ? "K_f line" : "secant") << "), phi_cv " << brief(c.phi_cv_deg, "%.1f")
            << " deg, psi_max " << brief(c.psi_max_deg, "%.1f") << " deg; Bolton phi_cv + 0.8 psi = "
            << brief(c.bolton_phi_peak_deg, "%.1f") << " deg\n"
            << "  " << brief(wall_s, "%.1f") << " s; wrote " << args.out_dir << ": summary.json, curve_*.csv"
            << (membrane ? ", barrel_*.csv, membrane_*.vtk" : "") << (args.specimen.empty() ? ", specimen.json" : "")
            << '\n';
}

}  // namespace

void register_lab_commands(CLI::App& app) {
  auto pack_args = std::make_shared<LabArgs>();
  pack_args->out_dir = "out/pack";
  CLI::App* pack =
      app.add_subcommand("pack", "Pack a specimen (periodic cell or gravity deposition in a cylinder) and save it");
  pack->add_option("config", pack_args->config, "lab-test config (JSON; see configs/README.md)")->required();
  pack->add_option("--out", pack_args->out_dir, "output folder")->capture_default_str();
  pack->add_option("--threads", pack_args->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  pack->callback([pack_args]() { run_pack(*pack_args); });

  auto tx_args = std::make_shared<LabArgs>();
  tx_args->out_dir = "out/triaxial";
  CLI::App* tx = app.add_subcommand(
      "triaxial", "Triaxial compression tests in a periodic cell, or between plates in a bonded-sphere membrane");
  tx->add_option("config", tx_args->config, "lab-test config (JSON; see configs/README.md)")->required();
  tx->add_option("--confining", tx_args->confining_Pa, "confining stresses [Pa], comma separated")
      ->delimiter(',')
      ->check(kFinite & CLI::PositiveNumber);
  tx->add_option("--specimen", tx_args->specimen, "a specimen.json from `soilunit pack` (default: pack one)");
  tx->add_option("--out", tx_args->out_dir, "output folder")->capture_default_str();
  tx->add_option("--threads", tx_args->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  tx->callback([tx_args]() { run_triaxial_command(*tx_args); });
}

}  // namespace soilunit
