// Assembly scene files (`soilunit assemble SCENE.json`, issue 25): a
// container and its regions, each naming the soil unit that fills it, read
// and checked like every input file (io/json_reader.hpp), and the units
// resolved against the library. Schema: configs/README.md, "Assembly scenes".
//
// A region's unit is one of
//  - {"id": N}: a calibrated library row (its campaign's target with the
//    calibrated parameters: soil_unit_lab);
//  - {"query": {"state": S, "psd": P}}: the newest calibrated row of that
//    density state and grading;
//  - {"near": {"phi_peak_deg": F, "D_rel_pct": D}, "tolerance": {...}}: the
//    calibrated row nearest to that state, refused with the nearest
//    candidates when none lies within the tolerance (default 1 deg, 3%);
//  - {"lab_config": FILE, "mu_sliding": M, "phi_peak_deg": F}: a lab config
//    outside the library (the report's Table 4.3.1.1 material), with an
//    optional sliding friction set on every pair of both stages and the
//    friction angle to set beside K0 (Jaky).
// Every unit's packing recipe must be the periodic cell's (its tile).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/body.hpp"
#include "library.hpp"

namespace soilunit::calibrator {

/// What the report says of a unit: where it came from and its library values.
struct SceneUnit {
  std::optional<std::int64_t> soil_unit_id;  ///< library row, if from the library
  nlohmann::json request;                    ///< the scene's unit object, as given
  double phi_peak_deg = NAN;                 ///< for Jaky's K0 = 1 - sin(phi); NaN when unknown
  double void_ratio = NAN;                   ///< the library row's e (its porosity e / (1 + e)); NaN when none
  double d_rel_pct = NAN;
};

struct AssemblyScene {
  std::string source;
  std::string description;
  assembly::AssemblySpec spec;  ///< units without their tiles until pack_tiles
  std::vector<SceneUnit> units;  ///< parallel to spec.units
  std::uint64_t seed = 1;        ///< of every unit's tile
  std::uint64_t tile_particles = 0;  ///< 0: each unit's own calibration size
  /// Steps each tile's isotropic compression may take, in place of (not
  /// beside) its unit's own packing.max_steps; 0: the unit's own. The one
  /// remedy a library row's fixed recipe allows.
  std::uint64_t tile_packing_max_steps = 0;
  /// A tile whose packing stops short of its stop rule is refused unless this
  /// is set; then it is used as it stands, with a warning.
  bool allow_unfinished_tiles = false;
  double rev_radius_m = 0.05;    ///< the report's REVs: 0.1 m across
  double rev_height_m = 0.2;     ///< and 0.2 m long, end to end on the axis
  std::array<int, 3> grid = {1, 1, 10};  ///< box REVs over the footprint, floor to surface
  /// A periodic box given in tiles ("tiles_x", "tiles_y"): its edges are
  /// whole numbers of the first region's tile, set by pack_tiles, so that
  /// unit's layers have no seam. {0, 0}: edges given in metres.
  std::array<std::uint64_t, 2> periodic_tiles = {0, 0};
  std::vector<nlohmann::json> region_requests;  ///< each region's unit object, as the scene wrote it
};

/// InputError at /revs/radius_m where the REVs on the axis do not fit
/// inside the container (a periodic box given in tiles: once it is sized).
void check_revs_fit(const AssemblyScene& scene);

/// Reads and checks a scene; `library` may be null when no region names a
/// library row (an InputError naming the key otherwise). Every failure is an
/// InputError naming the file, the key, the value and what is allowed.
AssemblyScene load_assembly_scene(const std::filesystem::path& path, library::Library* library,
                                  const std::string& library_path);

/// Packs every unit's tile with its own packing recipe (seed, size and step
/// limit of the scene), then refuses, before tiling, a body the memory cannot
/// hold. Tiles whose packing stops short of its stop rule are, once all are
/// packed, one SimulationError naming each and the keys that remedy it,
/// unless the scene allows unfinished tiles (then a warning each on `log`).
void pack_tiles(AssemblyScene& scene, std::ostream& log);

/// Sets a periodic box's edges and spans its layers over them (a box given
/// in tiles, once its tile is known, or as an engine's dump reports it).
void set_periodic_box(AssemblyScene& scene, double size_x_m, double size_y_m);

/// The region of each model species, as assembly::build_body numbers them:
/// each region's grain classes in turn, then the walls (regions.size()).
std::vector<std::uint16_t> region_of_species(const AssemblyScene& scene);

}  // namespace soilunit::calibrator
