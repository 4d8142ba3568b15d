#include "dialect_conversion_of_target.hpp"

#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "decks/lammps_deck.hpp"
#include "lab/lab_config.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;

/// One species pair in LAMMPS's terms, as a lab config's pair object.
json lammps_pair(const contact::LammpsEquivalent& e, bool rolling) {
  json p = {{"kn_N_m", e.pair.normal[0]},
            {"eta_n0", e.pair.normal[1]},
            {"kt_N_m", e.pair.tangential[0]},
            {"xgammat", e.pair.tangential[1]},
            {"mu_s", e.pair.tangential[2]}};
  if (rolling) p.update({{"k_roll_N_m", e.pair.rolling[0]}, {"gamma_roll_N_s_m", e.pair.rolling[1]}, {"mu_roll", e.pair.rolling[2]}});
  return p;
}

json convert_stage(const json& stage, const lab::LabConfig& config, const lab::StageModel& model, bool rolling,
                   const std::string& source, const std::string& path) {
  json out = stage;
  const std::size_t n = config.specimen.grains.size();
  std::vector<contact::LammpsEquivalent> pairs;
  try {
    // sds on every pair of both stages once one rolls (one rolling model per config).
    pairs = decks::lammps_equivalents(config, model, rolling);
  } catch (const std::invalid_argument& error) {
    throw InputError(source, path, error.what());
  }
  json list = json::array();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b) {
      json p = lammps_pair(pairs[a * n + b], rolling);
      if (a == 0 && b == 0) out["pair_defaults"] = p;
      p["species"] = {config.specimen.grains[a].material.name, config.specimen.grains[b].material.name};
      list.push_back(p);
    }
  // Every pair explicitly: an unlike pair's k_n follows both radii, not the
  // geometric mean LAMMPS would mix.
  if (n > 1) out["pairs"] = list;
  else out.erase("pairs");
  return out;
}

}  // namespace

json lammps_dialect_of(const json& doc, const std::string& source) {
  const bool target = doc.is_object() && doc.contains("lab");
  const std::string at = target ? "/lab" : "";
  const json lab_json = target ? doc["lab"] : doc;
  lab::LabConfig config;
  try {
    config = lab::parse_lab_config(lab_json.dump(), source);
  } catch (const InputError& e) {
    throw InputError(source, at + e.path(), e.message());
  }
  if (config.law.dialect != Dialect::kLsDyna)
    throw InputError(source, at + "/contact_law/dialect", "already in another engine's dialect; convert takes the report's law");
  if (lab_json.contains("direct_shear"))
    throw InputError(source, at + "/direct_shear", "the direct shear box has walls, which the lammps dialect has no law for");
  bool rolling = false;
  for (const lab::StageModel* stage : {&config.packing, &config.test})
    for (const PairCoefficients& c : stage->pair_coefficients) rolling = rolling || c.mu_rolling > 0;
  json lab_out = lab_json;
  lab_out["contact_law"] = {{"dialect", "lammps"},
                            {"normal", "hooke"},
                            {"damping", "velocity"},
                            {"tangential", "linear_history"},
                            {"rolling", rolling ? "sds" : "none"},
                            {"limit_damping", config.law.clamp_normal_force}};
  lab_out["packing"] = convert_stage(lab_json["packing"], config, config.packing, rolling, source, at + "/packing");
  if (lab_json.contains("triaxial"))
    lab_out["triaxial"] = convert_stage(lab_json["triaxial"], config, config.test, rolling, source, at + "/triaxial");
  if (!target) return lab_out;

  json out = doc;
  out["lab"] = lab_out;
  out["name"] = doc.value("name", std::string("target")) + "-lammps";
  out["description"] = "The lammps dialect of " + source +
                       " (soilunit convert: contact::lammps_equivalent_of_report at the species' radii, docs/decks.md). " +
                       doc.value("description", std::string());
  const json free = doc.value("free", json::array());
  for (std::size_t k = 0; k < free.size(); ++k) {
    const std::string name = free[k].value("name", std::string());
    const std::string path = "/free/" + std::to_string(k) + "/name";
    std::string renamed = name;
    for (const auto& [report, lammps] : {std::pair<std::string, std::string>{"mu_sliding", "mu_s"}, {"mu_rolling", "mu_roll"}}) {
      const std::size_t dot = name.find('.');
      const std::string key = dot == std::string::npos ? name : name.substr(dot + 1, name.find('@') - dot - 1);
      if (key == report) renamed = name.substr(0, dot + 1) + lammps + name.substr(dot + 1 + report.size());
    }
    if (renamed == name)
      throw InputError(source, path, "\"" + name + "\" has no lammps-dialect key: LAMMPS has one friction coefficient "
                                     "(mu_s = mu_sliding + mu_jamming) and no NDAMP, TDAMP or ShearK of its own; free "
                                     "mu_sliding or mu_rolling");
    if (renamed != name && name.find("mu_sliding") != std::string::npos) {
      // mu_s is mu_sliding + mu_jamming: the bounds of mu_sliding are not mu_s's unless jamming is 0.
      const lab::StageModel& stage = name.rfind("packing.", 0) == 0 ? config.packing : config.test;
      for (const PairCoefficients& c : stage.pair_coefficients)
        if (c.mu_jamming != 0)
          throw InputError(source, path, "\"" + name + "\" becomes mu_s = mu_sliding + mu_jamming, and this stage's "
                                         "mu_jamming is " + std::to_string(c.mu_jamming) + ": set mu_jamming 0 (or "
                                         "give the bounds of the sum) before converting");
    }
    if (renamed.find("mu_roll") != std::string::npos && !rolling)
      throw InputError(source, path, "\"" + name + "\": no stage rolls (mu_rolling 0 everywhere), so the converted "
                                     "config has no rolling model to tune; give mu_rolling > 0 in a stage");
    out["free"][k]["name"] = renamed;
  }
  return out;
}

}  // namespace soilunit::calibrator
