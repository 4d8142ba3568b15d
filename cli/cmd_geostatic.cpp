// soilunit geostatic DUMP --scene SCENE.json [--db FILE] [--out DIR]
//
// The geostatic report (geostatic_report.hpp) of a body another engine
// settled: the LAMMPS dump that `soilunit assemble --export lammps` asks for
// (id, type, radius, mass, position, velocity, and the per-atom pair stress
// of compute stress/atom, pressure x volume, which is minus each sphere's
// Love–Weber moment with the pair's virial split equally between its two
// spheres). The scene gives the regions and their units.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "assembly_scene.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/text_format.hpp"
#include "core/version.hpp"
#include "geostatic_report.hpp"
#include "io/json_reader.hpp"
#include "io/output.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct GeostaticArgs {
  std::string dump;
  std::string scene;
  std::string db = "soilunit.db";
  std::string out_dir = "out/geostatic";
};

struct DumpedBody {
  SimState state;
  std::vector<Mat3> moments_Nm;
  std::uint64_t step = 0;
  double box_lo[3] = {0, 0, 0}, box_hi[3] = {0, 0, 0};
};

/// Reads the last snapshot of a LAMMPS custom dump with the columns
/// lammps_body_deck.hpp asks for; InputError naming the file, the line and
/// what was expected.
DumpedBody read_lammps_dump(const std::string& path, std::size_t species_count, bool periodic_xy) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot be read (run the deck's in.settle to write it)");
  DumpedBody body;
  std::string line;
  std::size_t number = 0;
  auto fail = [&](const std::string& why) -> void { throw InputError(path, "line " + std::to_string(number), why); };
  auto next = [&](const char* what) {
    ++number;
    if (!std::getline(in, line)) fail(std::string("the file ends where ") + what + " was expected");
  };
  auto whole = [&](const char* what) -> std::uint64_t {
    std::istringstream w(line);
    std::uint64_t n = 0;
    std::string rest;
    if (!(w >> n) || (w >> rest)) fail(std::string("expected ") + what + " (a whole number), got \"" + line + "\"");
    return n;
  };
  auto header = [&](const char* item) {
    if (line.rfind(item, 0) != 0) fail(std::string("expected \"") + item + "\", got \"" + line + "\"");
  };
  const std::vector<std::string> expected = {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz",
                                             "c_stress[1]", "c_stress[2]", "c_stress[3]", "c_stress[4]",
                                             "c_stress[5]", "c_stress[6]"};
  bool any = false;
  while (true) {  // every snapshot; the last one stays
    ++number;
    if (!std::getline(in, line)) break;
    header("ITEM: TIMESTEP");
    next("the timestep");
    body.step = whole("the timestep");
    next("ITEM: NUMBER OF ATOMS");
    header("ITEM: NUMBER OF ATOMS");
    next("the number of atoms");
    const std::uint64_t atoms = whole("the number of atoms");
    if (atoms == 0) fail("the snapshot holds no atom");
    next("ITEM: BOX BOUNDS");
    header("ITEM: BOX BOUNDS");
    if (periodic_xy && line.find(" pp pp ") == std::string::npos)
      fail("the scene's box is periodic in x and y; this dump's box is not (\"" + line + "\")");
    for (int a = 0; a < 3; ++a) {
      next("the box's lo and hi");
      std::istringstream b(line);
      if (!(b >> body.box_lo[a] >> body.box_hi[a]) || !(body.box_hi[a] > body.box_lo[a]))
        fail("expected the box's lo and hi along " + std::string(config::kAxisNames[a]) + ", got \"" + line + "\"");
    }
    next("ITEM: ATOMS");
    std::istringstream columns_of(line);
    std::string word, item;
    columns_of >> word >> item;
    std::vector<std::string> columns;
    while (columns_of >> word) columns.push_back(word);
    if (item != "ATOMS" || columns != expected)
      fail("expected the columns \"id type radius mass x y z vx vy vz c_stress[1] ... c_stress[6]\" of the deck's "
           "dump, got \"" + line + "\"");
    SimState s;
    std::vector<Mat3> moments;
    std::vector<std::uint8_t> seen(atoms, 0);
    for (std::uint64_t k = 0; k < atoms; ++k) {
      next("an atom's row");
      std::istringstream row(line);
      std::uint64_t id = 0, type = 0;
      double v[14];
      bool ok = bool(row >> id >> type);
      for (double& x : v) ok = ok && bool(row >> x) && std::isfinite(x);
      std::string rest;
      if (!ok || (row >> rest))
        fail("expected 16 finite numbers (id, type, radius, mass, position, velocity, 6 stresses), got \"" + line + "\"");
      if (id < 1 || id > atoms || seen[id - 1])
        fail("atom id " + std::to_string(id) + " is not allowed: ids are 1 to " + std::to_string(atoms) + ", each once");
      seen[id - 1] = 1;
      if (type < 1 || type > species_count)
        fail("type " + std::to_string(type) + " is not one of the scene's " + std::to_string(species_count) +
             " grain species");
      if (!(v[0] > 0) || !(v[1] > 0)) fail("a sphere's radius and mass must be > 0: \"" + line + "\"");
      const double density = v[1] / (4.0 / 3.0 * kPi * v[0] * v[0] * v[0]);
      s.particles.add(ParticleId(id - 1), std::uint16_t(type - 1), Vec3(v[2], v[3], v[4]), v[0], density, 1.0, false);
      s.particles.set_velocity(Index(k), Vec3(v[5], v[6], v[7]));
      Mat3 m;
      m << v[8], v[11], v[12], v[11], v[9], v[13], v[12], v[13], v[10];
      moments.push_back(-m);  // LAMMPS's per-atom stress is minus the virial: tension positive
    }
    body.state = std::move(s);
    body.moments_Nm = std::move(moments);
    any = true;
  }
  if (!any) throw InputError(path, "", "holds no snapshot");
  return body;
}

/// The deck's settle.txt beside the dump: "steps ufr froude2 converged".
/// InputError where it is missing or says the body did not settle.
void require_settled(const std::string& dump) {
  const std::filesystem::path file = std::filesystem::path(dump).parent_path() / "settle.txt";
  std::ifstream in(file);
  long long steps = 0;
  double ufr = 0, froude2 = 0;
  int converged = -1;
  if (!(in >> steps >> ufr >> froude2 >> converged))
    throw InputError(file.string(), "", "the deck's record of the stop rule (beside " + dump +
                                            ") is missing or unreadable; run in.settle to the end");
  if (converged != 1)
    throw InputError(file.string(), "", "the body did not reach equilibrium in " + std::to_string(steps) +
                                            " steps (unbalanced-force ratio " + brief(ufr) + ", squared Froude number " +
                                            brief(froude2) + "); raise settle.max_steps and rerun the deck");
}

void run_geostatic(const GeostaticArgs& a) {
  std::optional<library::Library> lib;
  if (std::filesystem::is_regular_file(a.db)) lib.emplace(a.db);
  calibrator::AssemblyScene scene = calibrator::load_assembly_scene(a.scene, lib ? &*lib : nullptr, a.db);
  const std::vector<std::uint16_t> regions = calibrator::region_of_species(scene);
  require_settled(a.dump);
  DumpedBody body = read_lammps_dump(a.dump, regions.size() - 1,
                                     scene.spec.container.shape == assembly::ContainerShape::kPeriodicBox);
  if (scene.spec.container.shape == assembly::ContainerShape::kPeriodicBox)
    calibrator::set_periodic_box(scene, body.box_hi[0] - body.box_lo[0], body.box_hi[1] - body.box_lo[1]);
  calibrator::check_revs_fit(scene);
  StagedOutputDir out(a.out_dir, is_geostatic_output);
  const json geostatic = write_geostatic_report(body.state, body.moments_Nm, regions, scene, out);
  const json summary = {{"scene", a.scene},
                        {"dump", a.dump},
                        {"dump_step", body.step},
                        {"soilunit_version", soilunit::version()},
                        {"git_commit", soilunit::git_commit()},
                        {"geostatic", geostatic}};
  {
    AtomicFile file(out.file("summary.json"));
    file.stream() << summary.dump(2) << '\n';
    file.commit();
  }
  out.commit();
  std::cout << "geostatic " << a.dump << " (step " << body.step << ", " << body.state.particles.size()
            << " spheres): H_s " << brief(geostatic["surface_height_m"].get<double>(), "%.4f") << " m, porosity "
            << brief(geostatic["porosity"].get<double>(), "%.4f") << "; wrote " << a.out_dir
            << ": summary.json, revs.csv, grid.csv, regions.csv, body.vtk\n";
}

}  // namespace

void register_geostatic_command(CLI::App& app) {
  auto a = std::make_shared<GeostaticArgs>();
  CLI::App* c = app.add_subcommand("geostatic", "The geostatic report of a body another engine settled (the LAMMPS dump "
                                                "of `assemble --export lammps`)");
  c->add_option("dump", a->dump, "LAMMPS dump (body.dump)")->required();
  c->add_option("--scene", a->scene, "the assembly scene the deck was written from")->required();
  c->add_option("--db", a->db, "library database (where the scene names library rows)")->capture_default_str();
  c->add_option("--out", a->out_dir, "output folder")->capture_default_str();
  c->callback([a]() { run_geostatic(*a); });
}

}  // namespace soilunit
