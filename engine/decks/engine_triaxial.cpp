#include "decks/engine_triaxial.hpp"

#include "decks/lammps_deck.hpp"
#include "decks/liggghts_deck.hpp"
#include "decks/lsdyna_deck.hpp"
#include "decks/lsdyna_triaxial_deck.hpp"
#include "lab/periodic_tests.hpp"

namespace soilunit::decks {

void require_engine(const EngineProgram& program) {
  std::string missing;
  if (!engine_installed(program, &missing))
    throw EngineRunError(program.engine + ": " + missing + " is not on PATH (scripts/setup.sh installs Debian's "
                         "lammps, liggghts and openmpi-bin; $SOILUNIT_LAMMPS and $SOILUNIT_LIGGGHTS name other "
                         "executables)");
}

namespace {

const char* engine_title(const std::string& engine) {
  if (engine == "lammps") return "LAMMPS";
  if (engine == "liggghts") return "LIGGGHTS";
  throw std::invalid_argument("engine \"" + engine + "\": soilunit writes decks for lammps and liggghts");
}

}  // namespace

void require_triaxial_deck(const std::string& engine, const lab::LabConfig& config) {
  const char* title = engine_title(engine);
  if (config.apparatus != lab::TriaxialApparatus::kPeriodicCell ||
      config.packing_method != lab::PackingMethod::kIsotropicPeriodic)
    throw std::invalid_argument(config.source + ": soilunit writes " + title +
                                " decks of the periodic cell only (apparatus " +
                                lab::apparatus_name(config.apparatus) + ")");
  if (engine == "lammps")
    lammps_pair_coeff_lines(config, config.test);
  else
    liggghts_law_lines(config, config.test);
}

EngineDeck triaxial_deck(const std::string& engine, const lab::LabConfig& config, const lab::Specimen& specimen) {
  if (engine == "lsdyna") return lsdyna_triaxial_deck(config, specimen);
  engine_title(engine);
  return engine == "lammps" ? lammps_triaxial_deck(config, specimen) : liggghts_triaxial_deck(config, specimen);
}

EngineDeck specimen_deck(const std::string& engine, const lab::LabConfig& config, const lab::Specimen& specimen) {
  if (engine == "lsdyna") return lsdyna_specimen_deck(config, specimen);
  engine_title(engine);
  return engine == "lammps" ? lammps_specimen_deck(config, specimen) : liggghts_specimen_deck(config, specimen);
}

EngineTriaxialResult run_engine_triaxial(const EngineProgram& program, const lab::LabConfig& config,
                                         const lab::Specimen& specimen, const std::filesystem::path& dir) {
  require_engine(program);
  const EngineDeck deck = triaxial_deck(program.engine, config, specimen);
  write_deck(deck, dir);
  const double solids = lab::solid_volume_m3(specimen.state);
  const lab::GrainScale grains = lab::grain_scale(config.model_for(config.test), specimen.state);
  EngineTriaxialResult out;
  for (const DeckFile& f : deck.files) out.deck_text += f.name + "\n" + f.text;
  for (const DeckRun& run : deck.runs) {
    const EngineRunResult r = run_engine(program, dir, run);
    out.wall_s += r.wall_s;
    if (out.version.empty()) out.version = r.version;
    if (!r.completed)
      throw EngineRunError(program.engine + " (" + program.executable + ") on " + (dir / run.input).string() +
                           (r.exit_status != 0 ? ": exit status " + std::to_string(r.exit_status) + ", "
                                               : std::string(": stopped before its end mark, ")) +
                           (r.last_error.empty() ? std::string("no error line (see ") + (dir / run.log).string() + ")"
                                                 : "its last error: " + r.last_error));
    const double rate = config.triaxial.axial_strain_rate_1_s > 0
                            ? config.triaxial.axial_strain_rate_1_s
                            : lab::strain_rate_for_inertial_number(config.triaxial.inertial_number, grains,
                                                                   run.confining_Pa);
    EngineTriaxialCurve curve;
    try {
      curve = read_engine_triaxial_curve(dir / run.curve, solids, rate, grains);
    } catch (const std::runtime_error& e) {
      throw EngineRunError(program.engine + ": " + e.what());
    }
    out.tests.push_back(lab::test_properties(curve.run, run.confining_Pa));
    out.void_ratio0.push_back(curve.void_ratio0);
    out.curves.push_back(std::move(curve));
  }
  out.combined = lab::combine(out.tests);
  return out;
}

}  // namespace soilunit::decks
