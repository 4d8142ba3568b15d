// Calibration targets: what a campaign must reach and what it may change
// (schema in targets/README.md). A target holds a complete lab-test config
// (the specimen and both stages at their starting values), the free
// parameters with bounds, the goals with tolerances, the budget, the NLopt
// algorithm and the seeds. Checked at load like every input file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/lab_config.hpp"
#include "measured_curves.hpp"

namespace soilunit::calibrator {

/// Which stage of the lab config a free parameter belongs to.
enum class Stage { kPacking, kTest };

/// A free parameter: "packing.mu_sliding", "test.mu_rolling@primary", ...
/// Without "@species" it sets every species pair; with it, the species' self
/// pair, and the unlike pairs are re-mixed from the self pairs
/// (mix_pair_coefficients).
struct FreeParameter {
  std::string name;      ///< as written in the target
  Stage stage = Stage::kTest;
  std::string key;       ///< mu_sliding, mu_rolling, mu_jamming, NDAMP, TDAMP, ShearK
  std::optional<std::size_t> species;  ///< "@name"
  double lower = 0, upper = 1;
  double start = 0;      ///< default: the value in the lab config (clamped into bounds)
};

/// A goal: measured property within value +- tolerance. Objective terms are
/// ((measured - value) / tolerance)^2.
struct Goal {
  /// D_rel_pct, void_ratio, phi_peak_deg, phi_cv_deg, psi_max_deg, or a
  /// per-confinement property "KEY@<confining Pa>" (kPerConfinementProperties)
  std::string property;
  double value = 0;
  double tolerance = 1;
};

struct Target {
  std::string source;  ///< file name
  std::string name;
  std::string density_state;  ///< Table 3.4.3.1 category, stored with the soil unit
  std::string psd;            ///< "mono" or "binary"
  lab::LabConfig lab;
  nlohmann::json lab_json;  ///< the lab config as given (stored with the campaign)
  std::vector<FreeParameter> free;
  std::vector<Goal> goals;
  std::size_t density_evaluations = 12;
  std::size_t strength_evaluations = 24;
  /// NLopt searches side by side in each stage ("budget": {"starts": M};
  /// lockstep_searches.hpp): each round offers M points at once, each
  /// search may spend the stage's budget.
  std::size_t starts = 1;
  double wall_s = 3600;
  std::string optimizer = "LN_SBPLX";
  /// Seeds of the specimens every evaluation measures (common random
  /// numbers: the same seeds for every parameter point); the objective takes
  /// the mean property over them.
  std::vector<std::uint64_t> calibration_seeds = {1};
  std::vector<std::uint64_t> verification_seeds = {2, 3, 4};
  /// Engines to cross-check the soil unit in once it is stored ("crosscheck":
  /// ["lammps", "liggghts"]; docs/decks.md). Not part of the campaign's identity: adding
  /// it to a finished target runs only the cross-check.
  std::vector<std::string> crosscheck_engines;
  /// "full_size_check": true (or {"particles": N, "seeds": [...]}): once the
  /// unit is stored, rerun it on the full-size REV (full_size_check.hpp). Not
  /// part of the campaign's identity, like the cross-checks.
  bool full_size_check = false;
  std::uint64_t full_size_particles = 0;  ///< 0: the report's REV
  std::vector<std::uint64_t> full_size_seeds;  ///< empty: the first verification seed
  /// "start": "library": the search starts from the library's suggestion for
  /// the target's goals (suggest.hpp), in the surrogate's confidence box;
  /// "given" (the default): from the free parameters' start values.
  bool start_from_library = false;
  /// "measured_curves": laboratory curves the goal "curve_misfit" scores
  /// the strength stage against (measured_curves.hpp); empty if none.
  std::vector<MeasuredCurve> measured_curves;
  /// Canonical text of the whole target: its hash names the campaign.
  std::string canonical_text;

  std::vector<const FreeParameter*> free_in(Stage stage) const;
  std::vector<const Goal*> goals_in(Stage stage) const;  ///< density goals: D_rel_pct, void_ratio
};

Target load_target(const std::filesystem::path& path);
Target parse_target(const std::string& text, const std::string& source);

/// Applies parameter values (by FreeParameter::name) to a copy of the lab config.
lab::LabConfig apply_parameters(const Target& target, const std::map<std::string, double>& values);

/// Every parameter a campaign of this target could free, at `values` (the
/// free ones given there, the rest as the lab config fixes them): each
/// tunable key of both stages on the first species' self pair
/// ("packing.mu_sliding", "test.mu_jamming", ...) and on every other
/// species' self pair ("test.mu_sliding@secondary"). Campaigns that free different keys of the same lab
/// are compared on this common point (the library's surrogate, suggest.hpp).
std::map<std::string, double> full_parameter_point(const Target& target, const std::map<std::string, double>& values);

/// Equal for targets that differ only in tunable coefficients (the same
/// specimen, grains, law, apparatus and test settings, and psd): their
/// evaluations sample one response surface.
std::string compatibility_key(const Target& target);

/// Whether a goal property is measured by the density stage.
bool is_density_property(const std::string& property);
/// What each triaxial test measures at its own confinement, by the key its
/// goals, results and library rows use: q_peak_Pa, q_ultimate_Pa, E50_Pa
/// (secant at half the peak), poisson_ratio (small strain), psi_max_deg, phi_cv_deg.
extern const std::vector<std::string> kPerConfinementProperties;
/// The name of a per-confinement property at one confinement, as goals and
/// results spell it: "E50_Pa@70000" (Pa, to the unit).
std::string confinement_goal_name(const std::string& property, double confining_Pa);
/// The confinement key of a per-confinement name ("70000" of "E50_Pa@70000"),
/// with the property in *property; nullopt for any other name.
std::optional<std::string> confinement_of_goal(const std::string& name, std::string* property = nullptr);
/// "q_peak_Pa@70000".
std::string q_peak_goal_name(double confining_Pa);

}  // namespace soilunit::calibrator
