// The fuzz driver: mutated scene, lab and target files fed to soilunit's
// readers in this process. Every input must be accepted, or refused with an
// InputError whose message names the file; anything else (another
// exception, an InputError that does not name the file, a reader taking
// longer than the bound) is a finding. A crash fails the test by itself.
#pragma once

#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/scene_config.hpp"
#include "json_mutator.hpp"
#include "lab/lab_config.hpp"
#include "target.hpp"

namespace soilunit::fuzz {

struct FuzzTally {
  std::size_t inputs = 0, accepted = 0, refused = 0;
  std::vector<std::string> findings;  ///< what went wrong, with the input that did it
};

/// One reader on text named "fuzz.json".
using Reader = std::function<void(const std::string& text)>;

struct SeedFile {
  std::string path;  ///< relative to the source tree
  Reader read;
};

inline std::vector<SeedFile> seed_files() {
  const std::filesystem::path root = SOILUNIT_SOURCE_DIR;
  auto scene = [root](const std::string& text) { parse_scene(text, "fuzz.json", root / "configs"); };
  auto lab = [](const std::string& text) { lab::parse_lab_config(text, "fuzz.json"); };
  auto target = [](const std::string& text) { calibrator::parse_target(text, "fuzz.json"); };
  return {{"configs/ball_drop.json", scene},          {"configs/lammps_dialect.json", scene},
          {"configs/settling_bed_small.json", scene}, {"configs/triaxial_periodic.json", lab},
          {"configs/triaxial_membrane.json", lab},    {"configs/direct_shear_osullivan.json", lab},
          {"configs/pack_cylinder.json", lab},        {"configs/triaxial_periodic_lammps.json", lab},
          {"targets/quickstart.json", target},        {"targets/medium-binary.json", target},
          {"targets/lammps/loose.json", target}};
}

/// `per_seed` mutants of every seed file, from mutator seed `seed`; a
/// reader slower than `bound_s` on one input is a finding (a hang).
inline FuzzTally fuzz_input_readers(std::size_t per_seed, std::uint64_t seed, double bound_s) {
  FuzzTally t;
  JsonMutator mutator(seed);
  for (const SeedFile& f : seed_files()) {
    std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/" + f.path);
    const nlohmann::json base = nlohmann::json::parse(in);
    for (std::size_t k = 0; k < per_seed; ++k) {
      const std::string text = mutator.mutate(base);
      ++t.inputs;
      const auto start = std::chrono::steady_clock::now();
      std::string finding;
      try {
        f.read(text);
        ++t.accepted;
      } catch (const InputError& e) {
        ++t.refused;
        if (std::string(e.what()).rfind("fuzz.json", 0) != 0) finding = std::string("message without the file: ") + e.what();
      } catch (const std::exception& e) {
        finding = std::string("not an InputError: ") + e.what();
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (finding.empty() && s > bound_s) finding = "took " + std::to_string(s) + " s";
      if (!finding.empty() && t.findings.size() < 20)
        t.findings.push_back(f.path + " mutant " + std::to_string(k) + ": " + finding + "\n  input: " +
                             text.substr(0, 600));
    }
  }
  return t;
}

}  // namespace soilunit::fuzz
