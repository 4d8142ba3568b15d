#include "assembly_scene.hpp"

#include <algorithm>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/text_format.hpp"
#include "crosscheck.hpp"
#include "io/json_reader.hpp"
#include "lab/lab_program.hpp"
#include "suggest.hpp"

namespace soilunit::calibrator {
namespace {

using config::format_number;
using config::json;
using config::Obj;

/// A number of a row, NaN where the row has none (value() with a float NAN
/// default would round the double to float).
double row_number(const library::SoilUnitRecord& u, const char* key) {
  return u.row.contains(key) && u.row[key].is_number() ? u.row[key].get<double>() : std::nan("");
}

std::string row_line(const library::SoilUnitRecord& u) {
  std::ostringstream s;
  s << "id " << u.id << " (" << u.row.value("density_state", std::string("?")) << ", "
    << u.row.value("psd", std::string("?")) << ", phi_peak " << format_number(row_number(u, "phi_peak_deg"))
    << " deg, D_rel " << format_number(row_number(u, "relative_density_pct")) << "%)";
  return s.str();
}

SceneUnit library_unit_values(const library::SoilUnitRecord& u, const json& request) {
  SceneUnit out;
  out.soil_unit_id = u.id;
  out.request = request;
  out.phi_peak_deg = row_number(u, "phi_peak_deg");
  out.void_ratio = row_number(u, "void_ratio");
  out.d_rel_pct = row_number(u, "relative_density_pct");
  return out;
}

library::Library& need_library(const Obj& o, library::Library* library, const std::string& library_path) {
  if (!library)
    o.fail(o.path(), "names a library row, but no library was given: " + library_path + " (--db) does not exist");
  return *library;
}

/// The calibrated row a region's unit object names.
std::int64_t resolve_row(const Obj& u, library::Library* lib, const std::string& library_path) {
  if (u.has("id")) {
    const std::int64_t id = std::int64_t(u.whole("id", 1, "a soil unit id"));
    if (!need_library(u, lib, library_path).soil_unit(id))
      u.fail(u.at("id"), std::to_string(id) + " is not a soil unit of " + library_path + " (see `soilunit query`)");
    return id;
  }
  library::SoilUnitFilter filter;
  filter.source = "soilunit";  // a row with a campaign: its packing recipe is known
  if (u.has("query")) {
    const Obj q = u.object("query", {"state", "psd"}, "a library query");
    if (q.has("state")) filter.density_state = q.string("state");
    if (q.has("psd")) filter.psd = q.string("psd");
    std::vector<library::SoilUnitRecord> rows = need_library(u, lib, library_path).soil_units(filter);
    rows.erase(std::remove_if(rows.begin(), rows.end(), [](const auto& r) { return !r.campaign_id; }), rows.end());
    if (rows.empty()) {
      std::string held;
      for (const library::SoilUnitRecord& r : lib->soil_units({})) held += "\n  " + row_line(r);
      u.fail(u.at("query"), u.get("query").dump() + " matches no calibrated row of " + library_path +
                                (held.empty() ? " (the library is empty)" : "; it holds:" + held));
    }
    // The newest row of that state: the library's latest calibration of it.
    return std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.id < b.id; })->id;
  }
  const Obj near = u.object("near", {"phi_peak_deg", "D_rel_pct"}, "a requested state");
  const double phi = near.number("phi_peak_deg", config::Range{"the friction angle [deg]", 0.0, 90.0});
  const double d = near.number("D_rel_pct", config::Range{"the relative density [%]", -100.0, 200.0});
  double phi_tol = 1, d_tol = 3;
  if (u.has("tolerance")) {
    const Obj t = u.object("tolerance", {"phi_peak_deg", "D_rel_pct"}, "the tolerance of a requested state");
    phi_tol = t.number("phi_peak_deg", phi_tol, config::positive("the friction angle's tolerance [deg]"));
    d_tol = t.number("D_rel_pct", d_tol, config::positive("the relative density's tolerance [%]"));
  }
  std::vector<RankedUnit> ranked = rank_units_near(need_library(u, lib, library_path), phi, d, phi_tol, d_tol, filter);
  ranked.erase(std::remove_if(ranked.begin(), ranked.end(), [](const auto& r) { return !r.unit.campaign_id; }),
               ranked.end());
  if (ranked.empty() || ranked[0].distance > 1.0) {
    std::string nearest;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, ranked.size()); ++k)
      nearest += "\n  " + row_line(ranked[k].unit) + ", " + format_number(ranked[k].distance) + " tolerances away";
    u.fail(u.at("near"), "no calibrated row of " + library_path + " lies within phi_peak " + format_number(phi) +
                             " +- " + format_number(phi_tol) + " deg and D_rel " + format_number(d) + " +- " +
                             format_number(d_tol) + "%" + (nearest.empty() ? " (none calibrated)" : "; nearest:" + nearest));
  }
  return ranked[0].unit.id;
}

/// A region's unit, resolved: its lab config and what the report says of it.
std::pair<lab::LabConfig, SceneUnit> resolve_unit(const Obj& u, const json& request, const std::filesystem::path& scene_dir,
                                                  library::Library* lib, const std::string& library_path) {
  const int ways = int(u.has("id")) + int(u.has("query")) + int(u.has("near")) + int(u.has("lab_config"));
  if (ways != 1)
    u.fail(u.path(), "a unit is named by exactly one of \"id\", \"query\", \"near\" or \"lab_config\"; got " + request.dump());
  for (const char* key : {"mu_sliding", "phi_peak_deg"})
    if (u.has(key) && !u.has("lab_config"))
      u.fail(u.at(key), std::string("is allowed only with \"lab_config\" (a library row has its own parameters and friction angle)"));
  if (u.has("tolerance") && !u.has("near")) u.fail(u.at("tolerance"), "is allowed only with \"near\"");
  if (u.has("lab_config")) {
    const std::filesystem::path file = scene_dir / u.string("lab_config");
    lab::LabConfig config;
    try {
      config = lab::load_lab_config(file);
    } catch (const InputError& e) {
      u.fail(u.at("lab_config"), std::string("cannot be used: ") + e.what());
    }
    if (u.has("mu_sliding")) {
      const double mu = u.number("mu_sliding", config::non_negative("the sliding friction"));
      if (config.law.dialect != Dialect::kLsDyna)
        u.fail(u.at("mu_sliding"), "sets the report's law's sliding friction; " + file.string() + " is in another dialect");
      for (lab::StageModel* stage : {&config.packing, &config.test})
        for (PairCoefficients& c : stage->pair_coefficients) c.mu_sliding = mu;
    }
    SceneUnit info;
    info.request = request;
    info.phi_peak_deg = u.number("phi_peak_deg", std::nan(""), config::Range{"the friction angle [deg]", 0.0, 90.0, false, false});
    return {config, info};
  }
  const std::int64_t id = resolve_row(u, lib, library_path);
  SoilUnitLab row;
  try {
    row = soil_unit_lab(*lib, id);
  } catch (const std::invalid_argument& e) {
    u.fail(u.path(), "soil unit " + std::to_string(id) + " cannot fill a region: " + e.what());
  }
  return {row.config, library_unit_values(row.unit, request)};
}

assembly::Container read_container(const Obj& root, std::array<std::uint64_t, 2>& tiles) {
  const Obj c = root.object("container", {"shape", "radius_m", "size_x_m", "size_y_m", "tiles_x", "tiles_y"}, "the container");
  assembly::Container out;
  const std::string shape = c.string("shape");
  const std::vector<std::string> own = shape == "cylinder" ? std::vector<std::string>{"radius_m"}
                                       : shape == "box"    ? std::vector<std::string>{"size_x_m", "size_y_m"}
                                                           : std::vector<std::string>{"size_x_m", "size_y_m", "tiles_x", "tiles_y"};
  for (const char* key : {"radius_m", "size_x_m", "size_y_m", "tiles_x", "tiles_y"})
    if (c.has(key) && std::find(own.begin(), own.end(), key) == own.end() &&
        (shape == "cylinder" || shape == "box" || shape == "periodic_box"))
      c.fail(c.at(key), "is not a key of a " + shape + " (its keys: " + config::join(own) + ")");
  if (shape == "cylinder") {
    out.shape = assembly::ContainerShape::kCylinder;
    out.radius_m = c.number("radius_m", config::positive("the cylinder's radius [m]"));
  } else if (shape == "box" || shape == "periodic_box") {
    out.shape = shape == "box" ? assembly::ContainerShape::kBox : assembly::ContainerShape::kPeriodicBox;
    if (shape == "periodic_box" && (c.has("tiles_x") || c.has("tiles_y"))) {
      if (c.has("size_x_m") || c.has("size_y_m"))
        c.fail(c.path(), "a periodic box is given by its edges (size_x_m, size_y_m) or in tiles (tiles_x, tiles_y), not both");
      tiles[0] = c.whole("tiles_x", 1, 1, 1000, "the tiles along x");
      tiles[1] = c.whole("tiles_y", 1, 1, 1000, "the tiles along y");
      out.size_x_m = out.size_y_m = 1;  // placeholders until the tile is packed (pack_tiles)
    } else {
      out.size_x_m = c.number("size_x_m", config::positive("the box's x edge [m]"));
      out.size_y_m = c.number("size_y_m", config::positive("the box's y edge [m]"));
    }
  } else {
    c.fail(c.at("shape"), "\"" + shape + "\" is not allowed; a container is \"cylinder\", \"box\" or \"periodic_box\"");
  }
  return out;
}

assembly::RegionBox read_region_box(const Obj& r, const assembly::Container& c) {
  assembly::RegionBox box;
  const Vec3 footprint(c.half_x_m(), c.half_y_m(), 0.0);
  if (r.has("z_m") == r.has("box_m"))
    r.fail(r.path(), "a region is a layer (\"z_m\": [bottom, top]) or a block (\"box_m\": {\"lo\": [x, y, z], \"hi\": [...]}), one of the two");
  if (r.has("z_m")) {
    const json& z = r.array("z_m");
    if (z.size() != 2) r.fail(r.at("z_m"), "expected [bottom, top] in m, got " + z.dump());
    // A layer spans the footprint.
    box.lo_m = Vec3(-footprint.x(), -footprint.y(), r.checked_number(z[0], r.at("z_m") + "/0", config::non_negative("the layer's bottom [m]")));
    box.hi_m = Vec3(footprint.x(), footprint.y(), r.checked_number(z[1], r.at("z_m") + "/1", config::positive("the layer's top [m]")));
  } else {
    const Obj b = r.object("box_m", {"lo", "hi"}, "a block");
    box.lo_m = b.vec3("lo", config::any_finite("each corner coordinate [m]"));
    box.hi_m = b.vec3("hi", config::any_finite("each corner coordinate [m]"));
    if (box.lo_m.z() < 0) b.fail(b.at("lo"), "a block starts at or above the floor (z >= 0); got " + config::format_vec3(box.lo_m));
  }
  if (!((box.hi_m - box.lo_m).array() > 0).all())
    r.fail(r.path(), "the region's top corner must lie above its bottom corner on every axis (lo " +
                         config::format_vec3(box.lo_m) + ", hi " + config::format_vec3(box.hi_m) + ")");
  // What lies beyond the footprint holds nothing: clipped, so the tiles cover only the container.
  box.lo_m.head<2>() = box.lo_m.head<2>().cwiseMax(-footprint.head<2>());
  box.hi_m.head<2>() = box.hi_m.head<2>().cwiseMin(footprint.head<2>());
  assembly::Container tall = c;
  tall.height_m = box.hi_m.z();
  if (!((box.hi_m - box.lo_m).array() > 0).all() || !(assembly::volume_inside_m3(box, tall) > 0))
    r.fail(r.path(), "the region lies outside the container's footprint");
  return box;
}

}  // namespace

void check_revs_fit(const AssemblyScene& scene) {
  const assembly::Container& c = scene.spec.container;
  const double room = std::min(c.half_x_m(), c.half_y_m());
  if (scene.rev_radius_m > room)
    throw InputError(scene.source, "/revs/radius_m",
                     format_number(scene.rev_radius_m) + " m is not allowed; the REVs on the axis must fit inside the " +
                         std::string(assembly::container_shape_name(c.shape)) + " (half its width: " + format_number(room) +
                         " m; the report's 0.05 m needs a container at least 0.1 m across)");
}

AssemblyScene load_assembly_scene(const std::filesystem::path& path, library::Library* lib,
                                  const std::string& library_path) {
  const std::string source = path.string();
  const json doc = config::parse_strict(config::read_input_file(path, "assembly scene"), source);
  const Obj root(source, doc, "",
                 {"description", "container", "regions", "seed", "tile_particles", "tile_packing_max_steps",
                  "allow_unfinished_tiles", "settle", "revs", "grid"},
                 "an assembly scene");
  AssemblyScene scene;
  scene.source = source;
  scene.spec.source = source;
  scene.description = root.string("description", "");
  scene.spec.container = read_container(root, scene.periodic_tiles);
  scene.seed = root.whole("seed", 1, 0, "the tiles' seed");
  scene.tile_particles = root.whole("tile_particles", 0, 0, 10'000'000, "the spheres of each tile (0: the unit's own)");
  if (scene.tile_particles > 0 && scene.tile_particles < 10)
    root.fail(root.at("tile_particles"), std::to_string(scene.tile_particles) + " is not allowed; a tile holds at least 10 spheres");
  scene.tile_packing_max_steps = root.whole("tile_packing_max_steps", 0, 0, 10'000'000'000ULL,
                                            "the steps of each tile's packing (0: the unit's own)");
  scene.allow_unfinished_tiles = root.boolean("allow_unfinished_tiles", false);

  const json& regions = root.array("regions");
  if (regions.empty()) root.fail(root.at("regions"), "an assembly needs at least one region");
  std::vector<std::pair<json, std::size_t>> seen;  // each unit object the scene wrote, and its unit
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const Obj r(source, regions[k], root.at("regions") + "/" + std::to_string(k), {"name", "z_m", "box_m", "unit"},
                "a region");
    assembly::RegionFill fill;
    fill.name = r.string("name", "region_" + std::to_string(k));
    if (fill.name.empty() || fill.name.find_first_of(",\"\n\r/") != std::string::npos)
      r.fail(r.at("name"), "\"" + fill.name + "\" is not allowed; a region's name is not empty and holds no comma, "
                           "quote, slash or line break (it names CSV rows and species)");
    for (const assembly::RegionFill& other : scene.spec.regions)
      if (other.name == fill.name) r.fail(r.at("name"), "\"" + fill.name + "\" names two regions; each region's name is its own");
    fill.box = read_region_box(r, scene.spec.container);
    if (scene.periodic_tiles[0] > 0 && !r.has("z_m"))
      r.fail(r.path(), "a periodic box given in tiles holds layers only (\"z_m\"): its edges are known once the tile is packed");
    for (std::size_t other = 0; other < scene.spec.regions.size(); ++other)
      if (scene.spec.regions[other].box.overlaps(fill.box))
        r.fail(r.path(), "region \"" + fill.name + "\" overlaps region \"" + scene.spec.regions[other].name +
                             "\" (/regions/" + std::to_string(other) + "); regions may touch but not share volume");
    const Obj u = r.object("unit", {"id", "query", "near", "tolerance", "lab_config", "mu_sliding", "phi_peak_deg"},
                           "a region's soil unit");
    const auto same = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == r.get("unit"); });
    if (same != seen.end()) {
      fill.unit = same->second;
    } else {
      auto [config, info] = resolve_unit(u, r.get("unit"), path.parent_path(), lib, library_path);
      if (config.packing_method != lab::PackingMethod::kIsotropicPeriodic)
        u.fail(u.path(), "the unit is packed by gravity deposition in a cylinder; a region is tiled from a periodic "
                         "specimen (packing by isotropic compression)");
      // Two ways of naming one library row are one unit: one tile, one pattern.
      const auto same_row = std::find_if(scene.units.begin(), scene.units.end(), [&](const SceneUnit& known) {
        return info.soil_unit_id && known.soil_unit_id == info.soil_unit_id;
      });
      if (same_row != scene.units.end()) {
        fill.unit = std::size_t(same_row - scene.units.begin());
      } else {
        fill.unit = scene.spec.units.size();
        // Two units of one lab config differ by their friction: the label says which.
        const std::string label = info.soil_unit_id ? "soil unit " + std::to_string(*info.soil_unit_id)
                                  : u.has("mu_sliding") ? config.source + " at mu_sliding " + format_number(config.test.pair_coefficients.at(0).mu_sliding)
                                                        : config.source;
        scene.spec.units.push_back({label, std::move(config), {}});
        scene.units.push_back(info);
      }
      seen.emplace_back(r.get("unit"), fill.unit);
    }
    scene.spec.regions.push_back(fill);
    scene.region_requests.push_back(r.get("unit"));
  }
  // The container is filled to the top of its highest region.
  scene.spec.container.height_m = 0;
  for (const assembly::RegionFill& r : scene.spec.regions)
    scene.spec.container.height_m = std::max(scene.spec.container.height_m, r.box.hi_m.z());

  if (root.has("settle")) {
    const Obj s = root.object("settle", {"gravity_m_s2", "unbalanced_force_tolerance", "kinetic_energy_tolerance",
                                         "check_every_steps", "max_steps", "local_damping", "wall_mu_sliding",
                                         "soft_start_stiffness", "stiffening_local_damping"},
                              "the settling stage");
    assembly::SettleSettings& t = scene.spec.settle;
    t.gravity_m_s2 = s.number("gravity_m_s2", t.gravity_m_s2, config::positive("gravity [m/s^2]"));
    t.unbalanced_force_tolerance = s.number("unbalanced_force_tolerance", t.unbalanced_force_tolerance,
                                            config::Range{"the unbalanced-force ratio", 0.0, 1.0, false, true});
    t.kinetic_energy_tolerance = s.number("kinetic_energy_tolerance", t.kinetic_energy_tolerance,
                                          config::Range{"the kinetic-energy ratio", 0.0, 1e-2, false, true});
    t.check_every_steps = s.whole("check_every_steps", t.check_every_steps, 1, 100'000'000, "the steps between checks");
    t.max_steps = s.whole("max_steps", t.max_steps, 1, 10'000'000'000ULL, "the step limit");
    t.local_damping = s.number("local_damping", t.local_damping, config::Range{"the local damping", 0.0, 1.0, true, false});
    if (s.has("wall_mu_sliding"))
      t.wall_mu_sliding = s.number("wall_mu_sliding", config::non_negative("the walls' sliding friction"));
    t.soft_start_stiffness = s.number("soft_start_stiffness", t.soft_start_stiffness,
                                      config::Range{"the soft start's stiffness factor", 0.0, 1.0, false, true});
    t.stiffening_local_damping = s.number("stiffening_local_damping", t.stiffening_local_damping,
                                          config::Range{"the stiffening stages' local damping", 0.0, 1.0, true, false});
  }
  if (scene.spec.settle.soft_start_stiffness < 1)
    for (const assembly::AssemblyUnit& u : scene.spec.units)
      if (u.config.law.dialect != Dialect::kLsDyna)
        root.fail(root.at("settle") + "/soft_start_stiffness",
                  format_number(scene.spec.settle.soft_start_stiffness) + " scales the report's law's NormK; " + u.label +
                      " is in another engine's dialect, so only 1 is allowed");
  if (scene.spec.settle.wall_mu_sliding)
    for (const assembly::AssemblyUnit& u : scene.spec.units)
      if (u.config.law.dialect != Dialect::kLsDyna)
        root.fail(root.at("settle") + "/wall_mu_sliding",
                  "sets the report's law's sliding friction; " + u.label +
                      " is in another engine's dialect, whose grains meet the walls with their own pair");
  if (root.has("revs")) {
    const Obj r = root.object("revs", {"radius_m", "height_m"}, "the REVs on the axis");
    scene.rev_radius_m = r.number("radius_m", scene.rev_radius_m, config::positive("the REV's radius [m]"));
    scene.rev_height_m = r.number("height_m", scene.rev_height_m, config::positive("the REV's height [m]"));
  }
  if (scene.periodic_tiles[0] == 0) check_revs_fit(scene);
  if (root.has("grid")) {
    const Obj g = root.object("grid", {"cells"}, "the grid of REVs");
    const json& cells = g.array("cells");
    if (cells.size() != 3) g.fail(g.at("cells"), "expected [nx, ny, nz], got " + cells.dump());
    for (int k = 0; k < 3; ++k)
      scene.grid[k] = int(g.checked_whole(cells[k], g.at("cells") + "/" + std::to_string(k), 1, "a cell count", 1000));
    if (std::uint64_t(scene.grid[0]) * scene.grid[1] * scene.grid[2] > 100'000)
      g.fail(g.at("cells"), cells.dump() + " is not allowed; the grid holds at most 100,000 cells");
  }
  return scene;
}

void pack_tiles(AssemblyScene& scene, std::ostream& log) {
  // Every tile is packed before any is refused: the next run then knows all
  // the tiles that need more steps, not only the first.
  std::vector<std::string> unfinished;
  bool lab_config_unfinished = false;
  for (std::size_t k = 0; k < scene.spec.units.size(); ++k) {
    assembly::AssemblyUnit& u = scene.spec.units[k];
    lab::LabConfig config = u.config;
    config.specimen.seed = scene.seed;
    if (scene.tile_particles > 0) config.specimen.particles = scene.tile_particles;
    if (scene.tile_packing_max_steps > 0) config.packing_compression.max_steps = scene.tile_packing_max_steps;
    const lab::PackResult r = lab::pack_specimen(config);
    u.tile = r.specimen;
    u.tile_packing = r.compression;
    u.tile_packing_max_steps = config.packing_compression.max_steps;
    u.tile_void_ratio = r.void_ratio;
    log << "tile of " << u.label << ": " << config.specimen.particles << " spheres packed to e " << format_number(r.void_ratio)
        << " (D_rel " << format_number(100 * r.relative_density) << "%) in " << format_number(r.wall_s) << " s\n";
    if (r.compression.converged) continue;
    // The region would start from a packing its recipe did not finish.
    const Mat3& sigma = r.compression.stress_Pa;
    const std::string what =
        "the tile of " + u.label + " did NOT meet its packing's stop rule in " +
        std::to_string(config.packing_compression.max_steps) + " steps (axial stresses " + brief(sigma(0, 0)) + ", " +
        brief(sigma(1, 1)) + ", " + brief(sigma(2, 2)) + " Pa against its " +
        brief(config.packing_compression.pressure_Pa, "%g") + " Pa within " +
        brief(100 * config.packing_compression.stress_tolerance, "%g") + "%, unbalanced-force ratio " +
        brief(r.compression.unbalanced_force_ratio, "%.3g") + " against " +
        brief(config.packing_compression.unbalanced_force_tolerance, "%g") + ")";
    if (scene.allow_unfinished_tiles)
      log << "  warning: " << what << ": the region starts from an unfinished packing (allow_unfinished_tiles)\n";
    unfinished.push_back(what);
    lab_config_unfinished = lab_config_unfinished || !scene.units[k].soil_unit_id;
  }
  if (!unfinished.empty() && !scene.allow_unfinished_tiles) {
    std::string why = scene.source + ": ";
    for (std::size_t k = 0; k < unfinished.size(); ++k) why += (k ? "; " : "") + unfinished[k];
    why += scene.tile_packing_max_steps > 0
               ? ": raise the scene's tile_packing_max_steps"
               : std::string(": set the scene's tile_packing_max_steps above that step count (each unit's own "
                             "packing.max_steps now)") +
                     (lab_config_unfinished ? " or raise packing.max_steps in the lab config" : "");
    throw SimulationError(why + ", or set allow_unfinished_tiles to start the regions from such tiles as they stand; "
                                "nothing was written");
  }
  if (scene.periodic_tiles[0] > 0) {
    const Mat3& cell = scene.spec.units[scene.spec.regions[0].unit].tile.state.domain.cell_m;
    set_periodic_box(scene, double(scene.periodic_tiles[0]) * cell(0, 0), double(scene.periodic_tiles[1]) * cell(1, 1));
    check_revs_fit(scene);
    log << "periodic box: " << scene.periodic_tiles[0] << " x " << scene.periodic_tiles[1] << " tiles, "
        << format_number(scene.spec.container.size_x_m) << " m x " << format_number(scene.spec.container.size_y_m)
        << " m\n";
  }
  const double expected = assembly::expected_spheres(scene.spec);
  if (const std::string why = particles_beyond_memory(std::uint64_t(expected)); !why.empty())
    throw InputError(scene.source, "/regions", "the regions would hold about " + std::to_string(std::uint64_t(expected)) +
                                                   " spheres: " + why);
}

void set_periodic_box(AssemblyScene& scene, double size_x_m, double size_y_m) {
  assembly::Container& c = scene.spec.container;
  c.size_x_m = size_x_m, c.size_y_m = size_y_m;
  for (assembly::RegionFill& r : scene.spec.regions) {
    r.box.lo_m.head<2>() = Vec3(-size_x_m / 2, -size_y_m / 2, 0).head<2>();
    r.box.hi_m.head<2>() = Vec3(size_x_m / 2, size_y_m / 2, 0).head<2>();
  }
}

std::vector<std::uint16_t> region_of_species(const AssemblyScene& scene) {
  return assembly::region_of_species(scene.spec);
}

}  // namespace soilunit::calibrator
