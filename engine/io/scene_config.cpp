#include "io/scene_config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/dialect_reader.hpp"
#include "io/json_reader.hpp"
#include "io/particle_generators.hpp"

namespace soilunit {
namespace {

using namespace config;

// ---------------------------------------------------------------------------
// Domain and walls

Domain read_domain(const Obj& root) {
  const Obj o = root.object("domain", {"origin_m", "cell_m", "size_m", "periodic", "velocity_gradient_1_s"}, "domain");
  Domain d;
  d.origin_m = o.vec3("origin_m", Vec3::Zero(), any_finite("each coordinate"));
  if (o.has("cell_m") == o.has("size_m"))
    o.fail(o.path(), "give exactly one of \"cell_m\" (three edge vectors) or \"size_m\" (an axis-aligned box)");
  if (o.has("size_m")) {
    d.cell_m = o.vec3("size_m", positive("each box size")).asDiagonal();
  } else {
    const json& cell = o.get("cell_m");
    if (!cell.is_array() || cell.size() != 3)
      o.fail(o.at("cell_m"),
             "expected three edge vectors [[ax, ay, az], [bx, by, bz], [cx, cy, cz]], got " + cell.dump());
    for (int k = 0; k < 3; ++k)
      d.cell_m.col(k) = o.checked_vec3(cell[k], o.at("cell_m") + "/" + std::to_string(k), any_finite("each component"));
    // Relative test, so the check means the same for a 1 mm and a 1 km cell.
    const double scale = d.cell_m.col(0).norm() * d.cell_m.col(1).norm() * d.cell_m.col(2).norm();
    if (!(d.cell_m.determinant() > 1e-9 * scale))
      o.fail(o.at("cell_m"), cell.dump() + " is not allowed; the edge vectors a, b, c must span a volume and be "
                                           "right-handed ((a x b) . c > 0)");
  }
  if (o.has("periodic")) {
    const json& p = o.get("periodic");
    if (!p.is_array() || p.size() != 3 || !p[0].is_boolean() || !p[1].is_boolean() || !p[2].is_boolean())
      o.fail(o.at("periodic"), "expected three booleans [x, y, z], got " + p.dump());
    for (int k = 0; k < 3; ++k) d.periodic[k] = p[k].get<bool>();
  }
  if (o.has("velocity_gradient_1_s")) {
    const json& g = o.get("velocity_gradient_1_s");
    if (!g.is_array() || g.size() != 3)
      o.fail(o.at("velocity_gradient_1_s"), "expected a 3x3 matrix (three rows), got " + g.dump());
    for (int r = 0; r < 3; ++r)
      d.velocity_gradient_1_s.row(r) =
          o.checked_vec3(g[r], o.at("velocity_gradient_1_s") + "/" + std::to_string(r), any_finite("each entry"))
              .transpose();
  }
  return d;
}

bool valid_wall_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

WallServo read_servo(const Obj& wall, WallShape shape) {
  const Obj o = shape == WallShape::kPlane
                    ? wall.object("servo", {"target_pressure_Pa", "area_m2", "gain_m_per_s_Pa", "max_speed_m_s"},
                                  "a plane's servo")
                    : wall.object("servo",
                                  {"target_pressure_Pa", "area_m2", "height_m", "gain_m_per_s_Pa", "max_speed_m_s"},
                                  "a cylinder's servo");
  WallServo s;
  s.enabled = true;
  s.target_pressure_Pa = o.number("target_pressure_Pa", positive("the target pressure"));
  s.gain_m_per_s_Pa = o.number("gain_m_per_s_Pa", positive("the servo gain"));
  s.max_speed_m_s = o.number("max_speed_m_s", positive("the servo's maximum speed"));
  if (shape == WallShape::kPlane) {
    s.area_m2 = o.number("area_m2", positive("the loaded area"));
  } else {
    if (!o.has("area_m2") && !o.has("height_m"))
      o.fail(o.path(), "a cylinder's servo needs \"area_m2\" or \"height_m\" (area = 2 pi r height_m)");
    s.area_m2 = o.number("area_m2", 0.0, positive("the loaded area"));
    s.height_m = o.number("height_m", 0.0, positive("the loaded height"));
  }
  return s;
}

void read_walls(const Obj& root, const SpeciesTable& table, SimModel& model, SimState& state) {
  if (!root.has("walls")) return;
  const json& list = root.array("walls");
  std::set<std::string> names;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = root.at("walls") + "/" + std::to_string(k);
    if (!list[k].is_object() || !list[k].contains("type") || !list[k]["type"].is_string())
      throw InputError(root.file(), path, "a wall needs \"type\": \"plane\" or \"cylinder\"");
    const std::string type = list[k]["type"].get<std::string>();
    WallSpec w;
    if (type == "plane") {
      w.shape = WallShape::kPlane;
    } else if (type == "cylinder") {
      w.shape = WallShape::kCylinder;
    } else {
      throw InputError(root.file(), path + "/type",
                       "\"" + type + "\" is not allowed; a wall's type must be \"plane\" or \"cylinder\"");
    }
    const Obj o = w.shape == WallShape::kPlane
                      ? Obj(root.file(), list[k], path,
                            {"name", "type", "point_m", "normal", "species", "velocity_m_s", "servo"}, "a plane wall")
                      : Obj(root.file(), list[k], path,
                            {"name", "type", "point_m", "axis", "radius_m", "inside", "species", "velocity_m_s",
                             "radial_velocity_m_s", "servo"},
                            "a cylinder wall");
    w.name = o.string("name", "wall" + std::to_string(k));
    if (!valid_wall_name(w.name))
      o.fail(o.at("name"), "\"" + w.name + "\" is not allowed; a wall name uses only letters, digits, '_', '-' and "
                                           "'.' (it heads CSV columns)");
    if (!names.insert(w.name).second)
      o.fail(o.at("name"), "\"" + w.name + "\" is used twice; wall names must be unique");
    w.point_m = o.vec3("point_m", any_finite("each coordinate"));
    w.species = table.lookup(o, "species");
    w.velocity_m_s = o.vec3("velocity_m_s", w.velocity_m_s, any_finite("each component"));
    if (w.shape == WallShape::kPlane) {
      w.direction = o.direction("normal");
    } else {
      w.direction = o.direction("axis");
      w.radius_m = o.number("radius_m", positive("the cylinder radius"));
      w.inside = o.boolean("inside", w.inside);
      w.radial_velocity_m_s = o.number("radial_velocity_m_s", w.radial_velocity_m_s, any_finite("the radial velocity"));
    }
    if (o.has("servo")) w.servo = read_servo(o, w.shape);

    WallState s;
    s.point_m = w.point_m;
    s.radius_m = w.radius_m;
    s.velocity_m_s = w.velocity_m_s;
    s.radial_velocity_m_s = w.radial_velocity_m_s;
    model.walls.push_back(w);
    state.walls.push_back(s);
  }
}

// ---------------------------------------------------------------------------
// Integration, run length and output

void read_integration(const Obj& root, SimModel& model) {
  // Defaults are the SimModel's own, so they live in one place (model/model.hpp).
  model.gravity_m_s2 = root.vec3("gravity_m_s2", model.gravity_m_s2, any_finite("each component"));
  if (root.has("time_step_s") && root.has("time_step_factor"))
    root.fail(root.at("time_step_factor"), "give \"time_step_s\" or \"time_step_factor\", not both");
  model.time_step_s = root.number("time_step_s", model.time_step_s, positive("the time step"));
  model.time_step_factor =
      root.number("time_step_factor", model.time_step_factor, {"time_step_factor", 0.0, 1.0, false, true});
  model.skin_m = root.number("skin_m", model.skin_m, non_negative("the skin"));
  model.local_damping = root.number("local_damping", model.local_damping, {"local_damping", 0.0, 1.0, true, false});
}

RunSettings read_run(const Obj& root) {
  RunSettings run;
  if (root.has("duration_s") == root.has("steps"))
    root.fail("", "give exactly one of \"duration_s\" or \"steps\" (the run length)");
  // At most 1e6 s: at the engine's steps of microseconds, 1e12 steps; a longer
  // run is a typo, and 1e300 would overflow the step count.
  run.duration_s = root.number("duration_s", 0.0, {"the duration [s]", 0.0, 1e6, false, true});
  run.steps = root.whole("steps", 0, 0, std::uint64_t(1e15), "steps");
  return run;
}

OutputSettings read_output(const Obj& root) {
  OutputSettings out;
  if (!root.has("output")) return out;
  const Obj o = root.object("output", {"csv", "csv_every_steps", "vtk", "vtk_every_steps"}, "output");
  out.csv = o.boolean("csv", out.csv);
  out.csv_every_steps = o.whole("csv_every_steps", out.csv_every_steps, 1, "csv_every_steps");
  out.vtk = o.boolean("vtk", out.vtk);
  out.vtk_every_steps = o.whole("vtk_every_steps", out.vtk_every_steps, 0, "vtk_every_steps");
  return out;
}

}  // namespace

std::uint64_t RunSettings::steps_for(double dt_s) const {
  if (duration_s <= 0) return steps;
  // The tolerance keeps 0.1 s / 1e-4 s at 1000 steps despite rounding.
  const double steps_wanted = std::ceil(duration_s / dt_s - 1e-9);
  if (!(steps_wanted < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();  // never a wrapped count
  return static_cast<std::uint64_t>(steps_wanted);
}

Scene parse_scene(const std::string& json_text, const std::string& source, const std::filesystem::path& base_dir) {
  const json document = parse_strict(json_text, source);
  const Obj root(source, document, "",
                 {"description", "species", "pair_defaults", "pairs", "contact_law", "domain", "walls", "particles",
                  "gravity_m_s2", "time_step_s", "time_step_factor", "skin_m", "local_damping", "duration_s", "steps",
                  "output"},
                 "a scene");
  if (root.has("description") && !root.get("description").is_string())
    root.fail(root.at("description"), "expected a string, got " + root.get("description").dump());

  Scene scene;
  scene.model.source = source;
  const SpeciesTable table = read_species(root);
  scene.model.species = table.species;
  scene.model.law = read_contact_law(root);
  if (scene.model.law.dialect == Dialect::kLsDyna) scene.model.pair_coefficients = read_pairs(root, table);
  else scene.model.dialect_pairs = read_dialect_pairs(root, table, scene.model.law);
  scene.state.domain = read_domain(root);
  read_walls(root, table, scene.model, scene.state);
  read_particles(root, table, base_dir, scene.state);
  read_integration(root, scene.model);
  scene.run = read_run(root);
  scene.output = read_output(root);
  return scene;
}

Scene load_scene(const std::filesystem::path& path) {
  const std::string source = path.string();
  return parse_scene(read_input_file(path, "scene"), source, path.parent_path());
}

}  // namespace soilunit
