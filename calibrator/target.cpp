#include "target.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdio>

#include "contact/submodels/registry.hpp"
#include "core/coefficients.hpp"
#include "decks/engine_triaxial.hpp"
#include "io/json_reader.hpp"

namespace soilunit::calibrator {
namespace {

using namespace config;

/// Where a dialect's free parameter lives: the kind's parameter array of a
/// pair, and its index there (the chosen sub-model's parameter list).
struct DialectSlot {
  contact::SubModelKind kind;
  std::size_t index;
  const contact::SubModelParameter* parameter;
};

constexpr contact::SubModelKind kParameterKinds[] = {contact::SubModelKind::kNormal, contact::SubModelKind::kTangential,
                                                     contact::SubModelKind::kRolling};

std::optional<DialectSlot> dialect_slot(const ContactLawOptions& law, const std::string& key) {
  for (contact::SubModelKind kind : kParameterKinds) {
    const contact::SubModelInfo& info = contact::chosen_sub_model(law.dialect, law.sub_models, kind);
    for (std::size_t q = 0; q < info.parameters.size(); ++q)
      if (key == info.parameters[q].key) return DialectSlot{kind, q, &info.parameters[q]};
  }
  return std::nullopt;
}

double& dialect_value(DialectPairParameters& p, const DialectSlot& slot) {
  switch (slot.kind) {
    case contact::SubModelKind::kNormal: return p.normal[slot.index];
    case contact::SubModelKind::kTangential: return p.tangential[slot.index];
    default: return p.rolling[slot.index];
  }
}

/// The keys a target may free: the tunable rows of the coefficient table,
/// or under a dialect every parameter of the chosen sub-models.
std::vector<std::string> parameter_keys(const ContactLawOptions& law) {
  std::vector<std::string> keys;
  if (law.dialect != Dialect::kLsDyna) {
    for (contact::SubModelKind kind : kParameterKinds)
      for (const contact::SubModelParameter& p : contact::chosen_sub_model(law.dialect, law.sub_models, kind).parameters)
        keys.push_back(p.key);
    return keys;
  }
  for (const PairCoefficientInfo& info : pair_coefficient_table())
    if (info.tunable) keys.push_back(info.key);
  return keys;
}

const std::vector<std::string> kGoalProperties = {"D_rel_pct", "void_ratio", "phi_peak_deg", "phi_cv_deg", "psi_max_deg"};

/// The coefficient `key` of c (a key parse_target accepted).
double& coefficient(PairCoefficients& c, const std::string& key) {
  const PairCoefficientInfo* info = find_pair_coefficient(key);
  if (!info) throw std::logic_error("free parameter names no pair coefficient: " + key);
  return c.*info->member;
}

/// Value of a free parameter in the lab config (its self pair, or pair 0).
double current_value(const lab::LabConfig& lab, const FreeParameter& p) {
  const lab::StageModel& stage = p.stage == Stage::kPacking ? lab.packing : lab.test;
  const std::size_t n = lab.specimen.grains.size();
  const std::size_t s = p.species.value_or(0);
  if (lab.law.dialect != Dialect::kLsDyna) {
    DialectPairParameters d = stage.dialect_pairs[s * n + s];
    return dialect_value(d, *dialect_slot(lab.law, p.key));
  }
  PairCoefficients c = stage.pair_coefficients[s * n + s];
  return coefficient(c, p.key);
}

/// One entry of "free": "packing.KEY" or "test.KEY", optionally "@species",
/// KEY a tunable coefficient; bounds within its allowed values.
FreeParameter read_free_parameter(const Obj& o, const Target& t,
                                  const std::map<std::string, std::size_t>& species_index) {
  FreeParameter p;
  p.name = o.string("name");
  std::string rest = p.name;
  if (rest.rfind("packing.", 0) == 0) p.stage = Stage::kPacking, rest = rest.substr(8);
  else if (rest.rfind("test.", 0) == 0) p.stage = Stage::kTest, rest = rest.substr(5);
  else
    o.fail(o.at("name"), "\"" + p.name + "\" is not allowed; a free parameter is \"packing.KEY\" or \"test.KEY\" "
                                          "(optionally \"@species\"), KEY one of " + join(parameter_keys(t.lab.law)));
  if (const auto at = rest.find('@'); at != std::string::npos) {
    const std::string species = rest.substr(at + 1);
    rest = rest.substr(0, at);
    const auto it = species_index.find(species);
    if (it == species_index.end()) o.fail(o.at("name"), "unknown species \"" + species + "\" in \"" + p.name + "\"");
    p.species = it->second;
  }
  const ContactLawOptions& law = t.lab.law;
  const PairCoefficientInfo* info = law.dialect == Dialect::kLsDyna ? find_pair_coefficient(rest) : nullptr;
  const std::optional<DialectSlot> slot = law.dialect == Dialect::kLsDyna ? std::nullopt : dialect_slot(law, rest);
  if ((law.dialect == Dialect::kLsDyna && (!info || !info->tunable)) || (law.dialect != Dialect::kLsDyna && !slot))
    o.fail(o.at("name"), "\"" + rest + "\" is not a calibratable key" +
                             (law.dialect == Dialect::kLsDyna
                                  ? std::string()
                                  : std::string(" of the ") + contact::dialect_name(law.dialect) +
                                        " sub-models this lab config chose") +
                             "; allowed: " + join(parameter_keys(law)));
  p.key = rest;
  for (const FreeParameter& q : t.free)
    if (q.name == p.name) o.fail(o.at("name"), "\"" + p.name + "\" is listed twice");
  const json& bounds = o.array("bounds");
  if (bounds.size() != 2) o.fail(o.at("bounds"), "expected [lower, upper], got " + bounds.dump());
  const AllowedValues& allowed = info ? info->allowed : slot->parameter->allowed;
  const Range range{p.key.c_str(), allowed.lo, allowed.hi, allowed.lo_closed, allowed.hi_closed};
  p.lower = o.checked_number(bounds[0], o.at("bounds") + "/0", range);
  p.upper = o.checked_number(bounds[1], o.at("bounds") + "/1", range);
  if (!(p.lower < p.upper)) o.fail(o.at("bounds"), bounds.dump() + " is not allowed; need lower < upper");
  p.start = std::clamp(current_value(t.lab, p), p.lower, p.upper);
  p.start = o.number("start", p.start, {"the start value", p.lower, p.upper});
  return p;
}

void read_free_parameters(const Obj& root, Target& t) {
  std::map<std::string, std::size_t> species_index;
  for (std::size_t k = 0; k < t.lab.specimen.grains.size(); ++k) species_index[t.lab.specimen.grains[k].material.name] = k;
  const json& free = root.array("free");
  if (free.empty()) root.fail(root.at("free"), "give at least one free parameter");
  for (std::size_t k = 0; k < free.size(); ++k) {
    const Obj o(t.source, free[k], root.at("free") + "/" + std::to_string(k), {"name", "bounds", "start"},
                "a free parameter");
    t.free.push_back(read_free_parameter(o, t, species_index));
  }
}

/// "goals": the density and strength goals, each stage with free parameters
/// needing one.
void read_goals(const Obj& root, Target& t) {
  // Per-confinement goals name their confinement: "E50_Pa@70000" (Pa, as in lab.triaxial.confining_Pa).
  std::vector<std::string> goal_names = kGoalProperties;
  for (const std::string& property : kPerConfinementProperties)
    for (double sigma3 : t.lab.confining_Pa) goal_names.push_back(confinement_goal_name(property, sigma3));
  if (!t.measured_curves.empty()) goal_names.push_back("curve_misfit");
  const Obj goals = root.object("goals", Keys(goal_names.begin(), goal_names.end()), "goals");
  for (const std::string& property : goal_names) {
    if (!goals.has(property.c_str())) continue;
    const Obj g = goals.object(property.c_str(), {"value", "tolerance"}, "a goal");
    Goal goal;
    goal.property = property;
    goal.value = g.number("value", any_finite("the goal"));
    goal.tolerance = g.number("tolerance", positive("the tolerance"));
    t.goals.push_back(goal);
  }
  if (t.goals.empty()) goals.fail(goals.path(), "give at least one goal; allowed: " + join(goal_names));
  if (!t.measured_curves.empty() && std::none_of(t.goals.begin(), t.goals.end(), [](const Goal& g) {
        return g.property == "curve_misfit";
      }))
    goals.fail(goals.path(), "the target gives measured_curves but no \"curve_misfit\" goal to calibrate to them "
                             "(e.g. {\"value\": 0, \"tolerance\": 0.05}: 5% RMS of the peak deviator)");
  for (Stage stage : {Stage::kPacking, Stage::kTest}) {
    // Goals without free parameters are allowed: the stage is skipped and
    // the goals are checked on the verification seeds only (a target that
    // reuses a packing calibrated elsewhere).
    const char* what = stage == Stage::kPacking ? "density (packing.*; goals D_rel_pct, void_ratio)"
                                                : "strength (test.*; goals phi_*, psi_max_deg)";
    if (!t.free_in(stage).empty() && t.goals_in(stage).empty())
      root.fail("/goals", std::string("the ") + what + " stage has free parameters but no goal");
  }
}

/// "measured_curves": a CSV file (relative to the target's folder) or, as
/// the library stores a target, the curves inline.
void read_curves_of_target(const Obj& root, Target& t) {
  if (!root.has("measured_curves")) return;
  const json& v = root.get("measured_curves");
  if (v.is_string()) {
    const std::filesystem::path file = std::filesystem::path(t.source).parent_path() / v.get<std::string>();
    t.measured_curves = read_measured_curves(file, t.lab.confining_Pa, t.lab.triaxial.max_axial_strain);
    return;
  }
  t.measured_curves = measured_curves_from_json(v, t.source, root.at("measured_curves"), t.lab.confining_Pa,
                                                t.lab.triaxial.max_axial_strain);
}

/// "budget" and "optimizer".
void read_budget(const Obj& root, Target& t) {
  if (root.has("budget")) {
    const Obj b = root.object("budget", {"density_evaluations", "strength_evaluations", "starts", "wall_s"}, "budget");
    // At most 100,000 per stage: NLopt counts in an int, and each is a lab test of seconds or more.
    t.density_evaluations = b.whole("density_evaluations", t.density_evaluations, 1, 100000, "density_evaluations");
    t.strength_evaluations = b.whole("strength_evaluations", t.strength_evaluations, 1, 100000, "strength_evaluations");
    // Each start may spend the stage's budget: a few, or the cost runs away.
    t.starts = b.whole("starts", t.starts, 1, 64, "searches side by side per stage");
    t.wall_s = b.number("wall_s", t.wall_s, positive("the wall-time budget"));
  }
  t.optimizer = root.string("optimizer", t.optimizer);
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(t.optimizer.c_str());
  const bool derivative_free = t.optimizer.rfind("LN_", 0) == 0 || t.optimizer.rfind("GN_", 0) == 0;
  if (int(algorithm) < 0 || !derivative_free)
    root.fail(root.at("optimizer"), "\"" + t.optimizer + "\" is not allowed; use an NLopt derivative-free algorithm "
                                                          "by name (LN_SBPLX, LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, ...)");
}

/// "seeds": calibration and verification seeds, the latter fresh.
void read_seeds(const Obj& root, Target& t) {
  if (root.has("seeds")) {
    const Obj s = root.object("seeds", {"calibration", "verification"}, "seeds");
    auto seed_list = [&](const char* key, std::vector<std::uint64_t>& out) {
      if (!s.has(key)) return;
      const json& list = s.array(key);
      if (list.empty()) s.fail(s.at(key), std::string("give at least one ") + key + " seed");
      out.clear();
      for (std::size_t k = 0; k < list.size(); ++k)
        out.push_back(s.checked_whole(list[k], s.at(key) + "/" + std::to_string(k), 0, "a seed"));
    };
    seed_list("calibration", t.calibration_seeds);
    seed_list("verification", t.verification_seeds);
    for (std::uint64_t v : t.verification_seeds)
      for (std::uint64_t c : t.calibration_seeds)
        if (v == c)
          s.fail(s.at("verification"), "seed " + std::to_string(v) +
                                           " is also a calibration seed; verification needs fresh seeds");
  }
}

}  // namespace

bool is_density_property(const std::string& property) { return property == "D_rel_pct" || property == "void_ratio"; }

const std::vector<std::string> kPerConfinementProperties = {"q_peak_Pa",   "q_ultimate_Pa", "E50_Pa",
                                                             "poisson_ratio", "psi_max_deg", "phi_cv_deg"};

std::string confinement_goal_name(const std::string& property, double confining_Pa) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "@%.0f", confining_Pa);
  return property + buffer;
}

std::optional<std::string> confinement_of_goal(const std::string& name, std::string* property) {
  const auto at = name.find('@');
  if (at == std::string::npos) return std::nullopt;
  const std::string key = name.substr(0, at);
  if (std::find(kPerConfinementProperties.begin(), kPerConfinementProperties.end(), key) ==
      kPerConfinementProperties.end())
    return std::nullopt;
  if (property) *property = key;
  return name.substr(at + 1);
}

std::string q_peak_goal_name(double confining_Pa) { return confinement_goal_name("q_peak_Pa", confining_Pa); }

std::vector<const FreeParameter*> Target::free_in(Stage stage) const {
  std::vector<const FreeParameter*> out;
  for (const FreeParameter& p : free)
    if (p.stage == stage) out.push_back(&p);
  return out;
}

std::vector<const Goal*> Target::goals_in(Stage stage) const {
  std::vector<const Goal*> out;
  for (const Goal& g : goals)
    if (is_density_property(g.property) == (stage == Stage::kPacking)) out.push_back(&g);
  return out;
}

lab::LabConfig apply_parameters(const Target& target, const std::map<std::string, double>& values) {
  lab::LabConfig lab = target.lab;
  const std::size_t n = lab.specimen.grains.size();
  for (const FreeParameter& p : target.free) {
    const auto it = values.find(p.name);
    if (it == values.end()) continue;
    if (lab.law.dialect != Dialect::kLsDyna) {
      const DialectSlot slot = *dialect_slot(lab.law, p.key);
      std::vector<DialectPairParameters>& pairs = (p.stage == Stage::kPacking ? lab.packing : lab.test).dialect_pairs;
      if (!p.species) {
        for (DialectPairParameters& d : pairs) dialect_value(d, slot) = it->second;
        continue;
      }
      const std::size_t s = *p.species;
      dialect_value(pairs[s * n + s], slot) = it->second;
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = 0; b < n; ++b)
          // Only the freed parameter, as LAMMPS mixes it (the geometric mean):
          // the unlike pairs' other parameters may be their own (convert
          // writes k_n at both radii).
          if (a != b && (a == s || b == s))
            dialect_value(pairs[a * n + b], slot) =
                std::sqrt(dialect_value(pairs[a * n + a], slot) * dialect_value(pairs[b * n + b], slot));
      continue;
    }
    std::vector<PairCoefficients>& pairs =
        (p.stage == Stage::kPacking ? lab.packing : lab.test).pair_coefficients;
    if (!p.species) {
      for (PairCoefficients& c : pairs) coefficient(c, p.key) = it->second;
      continue;
    }
    const std::size_t s = *p.species;
    coefficient(pairs[s * n + s], p.key) = it->second;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        if (a != b && (a == s || b == s)) pairs[a * n + b] = mix_pair_coefficients(pairs[a * n + a], pairs[b * n + b]);
  }
  return lab;
}

std::map<std::string, double> full_parameter_point(const Target& target, const std::map<std::string, double>& values) {
  const lab::LabConfig lab = apply_parameters(target, values);
  std::map<std::string, double> point;
  for (Stage stage : {Stage::kPacking, Stage::kTest})
    for (const std::string& key : parameter_keys(lab.law)) {
      const std::string name = (stage == Stage::kPacking ? "packing." : "test.") + key;
      FreeParameter p;
      p.stage = stage, p.key = key;
      point[name] = current_value(lab, p);
      // The other species' self pairs by their "@species" names, whether or
      // not this target frees them: every campaign of a lab gives the same names.
      for (std::size_t s = 1; s < lab.specimen.grains.size(); ++s) {
        p.species = s;
        point[name + "@" + lab.specimen.grains[s].material.name] = current_value(lab, p);
      }
    }
  return point;
}

std::string compatibility_key(const Target& target) {
  json lab = target.lab_json;
  for (const char* stage : {"packing", "triaxial"})
    if (lab.contains(stage) && lab[stage].contains("pair_defaults"))
      for (const std::string& key : parameter_keys(target.lab.law)) lab[stage]["pair_defaults"].erase(key);
  // Key order of the JSON object is sorted (nlohmann::json's map): the dump is canonical.
  return target.psd + " " + lab.dump();
}

Target parse_target(const std::string& text, const std::string& source) {
  const json doc = parse_strict(text, source);
  const Obj root(source, doc, "",
                 {"description", "name", "density_state", "psd", "lab", "free", "goals", "budget", "optimizer", "seeds",
                  "crosscheck", "start", "measured_curves", "full_size_check"},
                 "a calibration target");
  Target t;
  t.source = source;
  t.name = root.string("name");
  t.density_state = root.string("density_state", t.name);
  t.psd = root.string("psd", "mono");
  if (t.psd != "mono" && t.psd != "binary")
    root.fail(root.at("psd"), "\"" + t.psd + "\" is not allowed; psd must be \"mono\" or \"binary\"");
  root.require("lab");
  t.lab_json = root.get("lab");
  // The lab config is checked by its own reader; its messages name the
  // target file and the key under /lab.
  try {
    t.lab = lab::parse_lab_config(t.lab_json.dump(), source);
  } catch (const InputError& e) {
    throw InputError(source, "/lab" + e.path(), e.message());
  }
  if (!t.lab.has_triaxial)
    root.fail("/lab/triaxial", "missing: a target is calibrated with the triaxial test (give a \"triaxial\" "
                               "section, whose \"apparatus\" picks the periodic cell or the membrane; direct shear is "
                               "not a calibration test)");
  if (t.psd == "binary" && t.lab.specimen.grains.size() < 2)
    root.fail(root.at("psd"), "\"binary\" needs two grain classes in /lab/specimen/grains");

  read_free_parameters(root, t);
  read_curves_of_target(root, t);
  read_goals(root, t);
  read_budget(root, t);
  read_seeds(root, t);
  if (root.has("full_size_check")) {
    const json& v = root.get("full_size_check");
    if (v.is_boolean()) {
      t.full_size_check = v.get<bool>();
    } else {
      const Obj f = root.object("full_size_check", {"particles", "seeds"}, "the full-size check");
      t.full_size_check = true;
      t.full_size_particles = f.whole("particles", 0, 10, 100000000, "the full-size specimen's particles");
      if (f.has("seeds")) {
        const json& list = f.array("seeds");
        for (std::size_t k = 0; k < list.size(); ++k)
          t.full_size_seeds.push_back(f.checked_whole(list[k], f.at("seeds") + "/" + std::to_string(k), 0, "a seed"));
      }
    }
  }
  const std::string start = root.string("start", "given");
  if (start != "given" && start != "library")
    root.fail(root.at("start"), "\"" + start + "\" is not allowed; \"given\" (the free parameters' start values) or "
                                "\"library\" (the library's suggestion for the goals, soilunit suggest)");
  t.start_from_library = start == "library";
  if (t.start_from_library) {
    bool phi = false, d_rel = false;
    for (const Goal& g : t.goals) phi = phi || g.property == "phi_peak_deg", d_rel = d_rel || g.property == "D_rel_pct";
    if (!phi || !d_rel)
      root.fail(root.at("start"), "\"library\" needs the goals the library's surrogate predicts: phi_peak_deg and "
                                  "D_rel_pct");
  }
  t.lab.specimen.seed = t.calibration_seeds.front();
  if (root.has("crosscheck")) {
    const json& engines = root.array("crosscheck");
    for (std::size_t k = 0; k < engines.size(); ++k) {
      const std::string at = root.at("crosscheck") + "/" + std::to_string(k);
      const std::string engine = engines[k].is_string() ? engines[k].get<std::string>() : "";
      if (engine != "lammps" && engine != "liggghts")
        root.fail(at, engines[k].dump() + " is not allowed; the engines soilunit cross-checks in: \"lammps\", "
                      "\"liggghts\"");
      try {
        decks::require_triaxial_deck(engine, t.lab);
      } catch (const std::invalid_argument& e) {
        // The message names the lab's source; fail() names the file and key itself.
        std::string why = e.what();
        if (why.rfind(t.lab.source + ": ", 0) == 0) why.erase(0, t.lab.source.size() + 2);
        root.fail(at, why);
      }
      // LIGGGHTS's epsd2 is LAMMPS's sds only at k_roll = k_t and no rolling
      // dashpot: a campaign that frees either would leave that form after its budget is spent.
      if (engine == "liggghts" && t.lab.law.dialect == Dialect::kLammps &&
          std::string(contact::chosen_sub_model(Dialect::kLammps, t.lab.law.sub_models, contact::SubModelKind::kRolling)
                          .name) == "sds")
        for (const FreeParameter& f : t.free)
          if (f.stage == Stage::kTest && (f.key == "kt_N_m" || f.key == "k_roll_N_m" || f.key == "gamma_roll_N_s_m"))
            root.fail(at, "\"liggghts\" cannot cross-check a campaign that frees " + f.name +
                              ": LIGGGHTS's epsd2 is LAMMPS's sds only at k_roll = k_t and gamma_roll 0");
      t.crosscheck_engines.push_back(engine);
    }
  }
  json canonical = doc;
  // The curves themselves, not their file's name: the campaign follows the
  // data, and its stored target reads back without the file.
  if (!t.measured_curves.empty()) {
    const json& v = doc["measured_curves"];
    canonical["measured_curves"] =
        measured_curves_json(v.is_string() ? v.get<std::string>() : v.value("file", std::string()), t.measured_curves);
  }
  canonical.erase("description");
  canonical.erase("crosscheck");
  canonical.erase("full_size_check");
  t.canonical_text = canonical.dump();
  return t;
}

Target load_target(const std::filesystem::path& path) {
  return parse_target(read_input_file(path, "target"), path.string());
}

}  // namespace soilunit::calibrator
