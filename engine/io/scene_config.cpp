#include "io/scene_config.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace soilunit {
namespace {

using json = nlohmann::json;
using Keys = std::vector<std::string_view>;

// ---------------------------------------------------------------------------
// Formatting values for messages

/// Shortest text that reads back to the same double (so messages quote exactly
/// the value the engine saw).
std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_vec3(const Vec3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
}

/// JSON pointer token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? ", " : "") + items[k];
  return out;
}

const char* const kAxisNames[3] = {"x", "y", "z"};

// ---------------------------------------------------------------------------
// Allowed ranges, with the message that names them

struct Range {
  const char* quantity;  ///< what the value is, for the message ("Poisson's ratio")
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true;
  bool hi_closed = true;

  bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  std::string describe() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    std::string s = std::string(quantity) + " must be ";
    if (has_lo && has_hi)
      return s + "in " + (lo_closed ? "[" : "(") + format_number(lo) + ", " + format_number(hi) +
             (hi_closed ? "]" : ")");
    if (has_lo) return s + (lo_closed ? ">= " : "> ") + format_number(lo);
    if (has_hi) return s + (hi_closed ? "<= " : "< ") + format_number(hi);
    return s + "finite";
  }
};

Range positive(const char* q) { return {q, 0.0, std::numeric_limits<double>::infinity(), false, true}; }
Range non_negative(const char* q) { return {q, 0.0}; }
Range unit_interval(const char* q) { return {q, 0.0, 1.0}; }
Range any_finite(const char* q) { return {q}; }

// ---------------------------------------------------------------------------
// Checked reading of one JSON object

/// One object of the scene file with its JSON pointer. The keys it may hold
/// are given up front, so a misspelt key fails at once with its path instead
/// of being silently ignored. (Marking keys as they are read and complaining
/// about the rest afterwards would need no list, but then a typo is reported
/// only after every value before it has been checked, and a key read on one
/// branch only, such as a cylinder's "axis", is easy to forget.)
class Obj {
 public:
  Obj(const std::string& file, const json& value, std::string path, const Keys& allowed, const char* what)
      : file_(file), value_(value), path_(std::move(path)) {
    if (!value_.is_object()) fail(path_, "expected an object (" + std::string(what) + "), got " + value_.dump());
    for (const auto& item : value_.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        fail(at(item.key()), "unknown key \"" + item.key() + "\"; allowed keys in " + what + ": " +
                                 join(std::vector<std::string>(allowed.begin(), allowed.end())));
    }
  }

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file_, path, message);
  }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string at(std::string_view key) const { return path_ + "/" + pointer_token(key); }
  bool has(const char* key) const { return value_.contains(key); }
  const json& get(const char* key) const { return value_.at(key); }

  void require(const char* key) const {
    if (!has(key)) fail(path_, "missing required key \"" + std::string(key) + "\"");
  }

  double number(const char* key, const Range& range) const {
    require(key);
    return checked_number(get(key), at(key), range);
  }
  double number(const char* key, double fallback, const Range& range) const {
    return has(key) ? checked_number(get(key), at(key), range) : fallback;
  }

  std::uint64_t whole(const char* key, std::uint64_t fallback, std::uint64_t min, const char* quantity) const {
    return has(key) ? checked_whole(get(key), at(key), min, quantity) : fallback;
  }
  std::uint64_t whole(const char* key, std::uint64_t min, const char* quantity) const {
    require(key);
    return checked_whole(get(key), at(key), min, quantity);
  }

  bool boolean(const char* key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!get(key).is_boolean()) fail(at(key), "expected true or false, got " + get(key).dump());
    return get(key).get<bool>();
  }

  std::string string(const char* key) const {
    require(key);
    if (!get(key).is_string()) fail(at(key), "expected a string, got " + get(key).dump());
    return get(key).get<std::string>();
  }
  std::string string(const char* key, const std::string& fallback) const {
    return has(key) ? string(key) : fallback;
  }

  Vec3 vec3(const char* key, const Range& component) const {
    require(key);
    return checked_vec3(get(key), at(key), component);
  }
  Vec3 vec3(const char* key, const Vec3& fallback, const Range& component) const {
    return has(key) ? checked_vec3(get(key), at(key), component) : fallback;
  }

  /// A direction: any non-zero vector, returned normalised.
  Vec3 direction(const char* key) const {
    const Vec3 v = vec3(key, any_finite("each component"));
    if (!(v.norm() > 0)) fail(at(key), get(key).dump() + " is not allowed; the " + key + " must be a non-zero vector");
    return v.normalized();
  }

  const json& array(const char* key) const {
    require(key);
    if (!get(key).is_array()) fail(at(key), "expected an array, got " + get(key).dump());
    return get(key);
  }

  Obj object(const char* key, const Keys& allowed, const char* what) const {
    require(key);
    return Obj(file_, get(key), at(key), allowed, what);
  }

  double checked_number(const json& v, const std::string& path, const Range& range) const {
    if (!v.is_number()) fail(path, "expected a number (" + std::string(range.quantity) + "), got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, v.dump() + " is not a finite number");
    if (!range.contains(d)) fail(path, v.dump() + " is not allowed; " + range.describe());
    return d;
  }

  std::uint64_t checked_whole(const json& v, const std::string& path, std::uint64_t min,
                              const char* quantity) const {
    const std::string rule = std::string(quantity) + " must be a whole number >= " + std::to_string(min);
    if (!v.is_number_unsigned()) fail(path, v.dump() + " is not allowed; " + rule);
    const std::uint64_t n = v.get<std::uint64_t>();
    if (n < min) fail(path, v.dump() + " is not allowed; " + rule);
    return n;
  }

  Vec3 checked_vec3(const json& v, const std::string& path, const Range& component) const {
    if (!v.is_array() || v.size() != 3) fail(path, "expected an array of 3 numbers, got " + v.dump());
    Vec3 out;
    for (int k = 0; k < 3; ++k) out[k] = checked_number(v[k], path + "/" + std::to_string(k), component);
    return out;
  }

 private:
  const std::string& file_;
  const json& value_;
  std::string path_;
};

// ---------------------------------------------------------------------------
// Strict parsing: JSON errors with their byte position, duplicate keys rejected

/// nlohmann keeps the last of two equal keys without a word; in a scene file
/// that is almost always a copy-paste slip, so the parse callback tracks the
/// JSON pointer of the key being read and rejects a repeat.
json parse_strict(const std::string& text, const std::string& file) {
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  auto pointer = [&stack] {
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.is_array ? std::to_string(f.index) : pointer_token(f.key));
    return p;
  };
  auto element_done = [&stack] {
    if (!stack.empty() && stack.back().is_array) ++stack.back().index;
  };
  json::parser_callback_t callback = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        stack.emplace_back();
        stack.back().is_array = event == json::parse_event_t::array_start;
        break;
      case json::parse_event_t::key: {
        Frame& top = stack.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second)
          throw InputError(file, pointer(), "duplicate key \"" + top.key + "\"; each key may appear once");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        element_done();
        break;
      case json::parse_event_t::value: element_done(); break;
    }
    return true;
  };
  try {
    return json::parse(text, callback);
  } catch (const json::parse_error& e) {
    std::string detail = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line and column.
    if (const auto close = detail.find("] "); detail.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      detail = detail.substr(close + 2);
    throw InputError(file, "", "malformed JSON at byte " + std::to_string(e.byte) + ": " + detail);
  }
}

// ---------------------------------------------------------------------------
// Species and pair coefficients

struct SpeciesTable {
  std::vector<Species> species;
  std::map<std::string, std::uint16_t> index;

  /// The species named by `key`; may be left out only when there is one species.
  std::uint16_t lookup(const Obj& o, const char* key) const {
    if (!o.has(key)) {
      if (species.size() == 1) return 0;
      o.fail(o.path(), std::string("missing required key \"") + key +
                           "\"; it may be left out only when one species is defined");
    }
    return lookup_name(o, o.get(key), o.at(key));
  }
  std::uint16_t lookup_name(const Obj& o, const json& name, const std::string& path) const {
    if (!name.is_string()) o.fail(path, "expected a species name, got " + name.dump());
    const auto it = index.find(name.get<std::string>());
    if (it == index.end()) {
      std::vector<std::string> known;
      for (const auto& s : species) known.push_back("\"" + s.name + "\"");
      o.fail(path, "unknown species " + name.dump() + "; defined species: " + join(known));
    }
    return it->second;
  }
};

SpeciesTable read_species(const Obj& root) {
  SpeciesTable table;
  const json& list = root.array("species");
  if (list.empty()) root.fail(root.at("species"), "a scene needs at least one species");
  if (list.size() > std::numeric_limits<std::uint16_t>::max())
    root.fail(root.at("species"), std::to_string(list.size()) + " species is too many; at most 65535");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Obj o(root.file(), list[k], root.at("species") + "/" + std::to_string(k),
                {"name", "density_kg_m3", "youngs_modulus_Pa", "poisson_ratio"}, "a species");
    Species s;
    s.name = o.string("name");
    if (s.name.empty()) o.fail(o.at("name"), "\"\" is not allowed; a species needs a non-empty name");
    if (table.index.count(s.name))
      o.fail(o.at("name"), "\"" + s.name + "\" is defined twice; species names must be unique");
    s.density_kg_m3 = o.number("density_kg_m3", s.density_kg_m3, positive("the density"));
    s.youngs_modulus_Pa = o.number("youngs_modulus_Pa", s.youngs_modulus_Pa, positive("Young's modulus"));
    s.poisson_ratio = o.number("poisson_ratio", s.poisson_ratio, {"Poisson's ratio", 0.0, 0.5, true, false});
    table.index[s.name] = static_cast<std::uint16_t>(k);
    table.species.push_back(s);
  }
  return table;
}

/// Keys of a pair entry; pair_defaults takes the same without "species".
Keys pair_keys(bool with_species) {
  Keys keys = {"NormK", "ShearK", "NDAMP", "TDAMP", "mu_sliding", "mu_jamming", "mu_rolling", "GAMMA_N_m", "VOL",
               "ANG_deg"};
  if (with_species) keys.insert(keys.begin(), "species");
  return keys;
}

/// Reads the coefficient keys of a pair object; keys it leaves out keep their value in c.
PairCoefficients read_coefficients(const Obj& o, PairCoefficients c) {
  if (o.has("NormK")) {
    c.norm_k = o.number("NormK", any_finite("NormK"));
    if (c.norm_k == 0)
      o.fail(o.at("NormK"), "0 is not allowed; NormK must be > 0 (scale factor) or < 0 (|NormK| is k_N in N/m)");
  }
  c.shear_k = o.number("ShearK", c.shear_k, positive("ShearK"));
  c.ndamp = o.number("NDAMP", c.ndamp, unit_interval("NDAMP"));
  c.tdamp = o.number("TDAMP", c.tdamp, unit_interval("TDAMP"));
  c.mu_sliding = o.number("mu_sliding", c.mu_sliding, non_negative("the sliding friction coefficient"));
  c.mu_jamming = o.number("mu_jamming", c.mu_jamming, non_negative("the shear jamming coefficient"));
  c.mu_rolling = o.number("mu_rolling", c.mu_rolling, non_negative("the rolling friction coefficient"));
  c.capillary_gamma_N_m = o.number("GAMMA_N_m", c.capillary_gamma_N_m, non_negative("the surface tension GAMMA"));
  c.capillary_vol = o.number("VOL", c.capillary_vol, non_negative("the bridge volume parameter VOL"));
  c.capillary_angle_deg =
      o.number("ANG_deg", c.capillary_angle_deg, {"the contact angle ANG", 0.0, 90.0, true, false});
  // A bridge with surface tension but no liquid has no geometry (Eqn 2.4.7.10).
  if (c.capillary_gamma_N_m > 0 && c.capillary_vol <= 0)
    o.fail(o.path(), "GAMMA_N_m = " + format_number(c.capillary_gamma_N_m) +
                         " needs VOL > 0 (the liquid bridge volume); set VOL or GAMMA_N_m = 0");
  return c;
}

std::vector<PairCoefficients> read_pairs(const Obj& root, const SpeciesTable& table) {
  const std::size_t n = table.species.size();
  PairCoefficients defaults;
  if (root.has("pair_defaults"))
    defaults = read_coefficients(root.object("pair_defaults", pair_keys(false), "pair_defaults"), defaults);

  std::vector<PairCoefficients> matrix(n * n, defaults);
  std::vector<std::string> given(n * n);  // path of the entry that set a pair, "" if none
  if (root.has("pairs")) {
    const json& list = root.array("pairs");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Obj o(root.file(), list[k], root.at("pairs") + "/" + std::to_string(k), pair_keys(true), "a pair");
      o.require("species");
      const json& names = o.get("species");
      if (!names.is_array() || names.size() != 2)
        o.fail(o.at("species"), "expected two species names [\"A\", \"B\"], got " + names.dump());
      const std::size_t a = table.lookup_name(o, names[0], o.at("species") + "/0");
      const std::size_t b = table.lookup_name(o, names[1], o.at("species") + "/1");
      if (!given[a * n + b].empty())
        o.fail(o.at("species"), "the pair " + names.dump() + " is already given at " + given[a * n + b]);
      // Keys a pair leaves out come from pair_defaults, self or unlike pair alike.
      const PairCoefficients c = read_coefficients(o, defaults);
      matrix[a * n + b] = matrix[b * n + a] = c;
      given[a * n + b] = given[b * n + a] = o.path();
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!given[a * n + b].empty()) continue;
      const PairCoefficients& ca = matrix[a * n + a];
      const PairCoefficients& cb = matrix[b * n + b];
      // The mean of a relative NormK and an absolute k_N means nothing.
      if ((ca.norm_k > 0) != (cb.norm_k > 0))
        root.fail(root.at("pairs"), "cannot mix NormK = " + format_number(ca.norm_k) + " of \"" +
                                        table.species[a].name + "\" with NormK = " + format_number(cb.norm_k) +
                                        " of \"" + table.species[b].name +
                                        "\" (one relative, one absolute); give the pair [\"" +
                                        table.species[a].name + "\", \"" + table.species[b].name + "\"] explicitly");
      matrix[a * n + b] = matrix[b * n + a] = mix_pair_coefficients(ca, cb);
    }
  }
  return matrix;
}

ContactLawOptions read_contact_law(const Obj& root) {
  ContactLawOptions law;
  if (!root.has("contact_law")) return law;
  const Obj o = root.object("contact_law", {"normal", "friction_combination", "clamp_normal_force"}, "contact_law");
  const std::string normal = o.string("normal", "linear");
  if (normal == "linear") law.normal_law = NormalLaw::kLinear;
  else if (normal == "hertz_mindlin") law.normal_law = NormalLaw::kHertzMindlin;
  else o.fail(o.at("normal"), "\"" + normal + "\" is not allowed; normal must be \"linear\" or \"hertz_mindlin\"");
  const std::string rule = o.string("friction_combination", "additive");
  if (rule == "additive") law.friction_combination = FrictionCombination::kAdditive;
  else if (rule == "tangent_sum") law.friction_combination = FrictionCombination::kTangentSum;
  else
    o.fail(o.at("friction_combination"),
           "\"" + rule + "\" is not allowed; friction_combination must be \"additive\" or \"tangent_sum\"");
  law.clamp_normal_force = o.boolean("clamp_normal_force", law.clamp_normal_force);
  return law;
}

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
// Particle generators

/// Uniform numbers from a seed, the same on every platform: std::mt19937_64 is
/// fully specified by the standard, the <random> distributions are not.
class UniformSampler {
 public:
  explicit UniformSampler(std::uint64_t seed) : engine_(seed) {}
  /// In [0, 1), from the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

 private:
  std::mt19937_64 engine_;
};

/// Appends particles with ids in generation order and checks each against
/// the domain: inside along non-periodic axes, wrapped into the cell along
/// periodic ones.
class ParticleSink {
 public:
  ParticleSink(const std::string& file, const SpeciesTable& table, const Domain& domain, ParticleArrays& particles)
      : file_(file), table_(table), domain_(domain), particles_(particles), inverse_cell_(domain.cell_m.inverse()) {
    axis_aligned_ = domain.cell_m.isDiagonal(0.0);
  }

  /// where: the generator's JSON path; what: the particle within it ("lattice site (0, 1, 2)").
  void add(std::uint16_t species, const Vec3& position_m, double radius_m, const Vec3& velocity_m_s,
           const Vec3& angular_velocity_rad_s, bool fixed, const std::string& where, const std::string& what) {
    add_placed(species, place_in_domain(position_m, where, what), radius_m, velocity_m_s, angular_velocity_rad_s,
               fixed);
  }

  /// Appends a particle whose position already went through place_in_domain.
  void add_placed(std::uint16_t species, const Vec3& position_m, double radius_m, const Vec3& velocity_m_s,
                  const Vec3& angular_velocity_rad_s, bool fixed) {
    const ParticleId id = static_cast<ParticleId>(particles_.size());
    const Species& s = table_.species[species];
    particles_.add(id, species, position_m, radius_m, s.density_kg_m3, s.bulk_modulus_Pa(), fixed);
    particles_.set_velocity(id, velocity_m_s);
    particles_.set_angular_velocity(id, angular_velocity_rad_s);
  }

  /// The position of the next particle wrapped into the cell along periodic
  /// axes; throws if it lies outside along a non-periodic one (the engine
  /// would stop at step 0).
  Vec3 place_in_domain(const Vec3& position_m, const std::string& where, const std::string& what) const {
    const std::string who = "particle " + std::to_string(particles_.size()) + " (" + what + ")";
    const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
    Vec3 placed = position_m;
    for (int k = 0; k < 3; ++k) {
      if (domain_.periodic[k]) {
        if (s[k] < 0 || s[k] >= 1) placed -= std::floor(s[k]) * domain_.cell_m.col(k);
        continue;
      }
      if (s[k] >= 0 && s[k] <= 1) continue;
      if (axis_aligned_) {
        const double lo = domain_.origin_m[k], hi = lo + domain_.cell_m(k, k);
        throw InputError(file_, where,
                         who + " has " + kAxisNames[k] + " = " + format_number(position_m[k]) +
                             " m, outside the domain: along non-periodic axis " + kAxisNames[k] +
                             " its centre must lie in [" + format_number(lo) + ", " + format_number(hi) + "] m");
      }
      throw InputError(file_, where,
                       who + " at " + format_vec3(position_m) + " m is outside the domain: its fractional coordinate " +
                           format_number(s[k]) + " along non-periodic cell edge " + std::to_string(k) +
                           " must lie in [0, 1]");
    }
    return placed;
  }

  const Domain& domain() const { return domain_; }
  const ParticleArrays& particles() const { return particles_; }

 private:
  const std::string& file_;
  const SpeciesTable& table_;
  const Domain& domain_;
  ParticleArrays& particles_;
  Mat3 inverse_cell_;
  bool axis_aligned_ = true;
};

void generate_lattice(const Obj& o, const SpeciesTable& table, ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  const double radius = o.number("radius_m", positive("the radius"));
  const Vec3 origin = o.vec3("origin_m", any_finite("each coordinate"));
  o.require("spacing_m");
  const Vec3 spacing = o.get("spacing_m").is_number()
                           ? Vec3::Constant(o.number("spacing_m", positive("the lattice spacing")))
                           : o.vec3("spacing_m", positive("the lattice spacing"));
  o.require("counts");
  const json& counts_json = o.get("counts");
  if (!counts_json.is_array() || counts_json.size() != 3)
    o.fail(o.at("counts"), "expected three site counts [nx, ny, nz], got " + counts_json.dump());
  std::uint64_t counts[3];
  for (int k = 0; k < 3; ++k)
    counts[k] = o.checked_whole(counts_json[k], o.at("counts") + "/" + std::to_string(k), 1, "a site count");
  for (int k = 0; k < 3; ++k) {
    if (counts[k] > 1 && spacing[k] < 2 * radius)
      o.fail(o.at("spacing_m"), "spacing " + format_number(spacing[k]) + " m along " + kAxisNames[k] +
                                    " is less than the diameter " + format_number(2 * radius) +
                                    " m; neighbouring spheres would overlap");
  }
  const std::uint64_t sites = counts[0] * counts[1] * counts[2];
  const std::uint64_t max_count = o.whole("max_count", sites, 0, "max_count");
  const double jitter = o.number("jitter_m", 0.0, non_negative("the position jitter"));
  const double velocity_jitter = o.number("velocity_jitter_m_s", 0.0, non_negative("the velocity jitter"));
  const Vec3 velocity = o.vec3("velocity_m_s", Vec3::Zero(), any_finite("each component"));
  UniformSampler rng(o.whole("seed", 1, 0, "the seed"));

  // x fastest, then y, then z: the bed fills layer by layer from the bottom.
  std::uint64_t made = 0;
  for (std::uint64_t iz = 0; iz < counts[2]; ++iz) {
    for (std::uint64_t iy = 0; iy < counts[1]; ++iy) {
      for (std::uint64_t ix = 0; ix < counts[0] && made < max_count; ++ix, ++made) {
        Vec3 p = origin + Vec3(ix * spacing.x(), iy * spacing.y(), iz * spacing.z());
        // Draw order per site: 3 position jitters, then 3 velocity jitters.
        if (jitter > 0)
          for (int k = 0; k < 3; ++k) p[k] += rng.uniform(-jitter, jitter);
        Vec3 v = velocity;
        if (velocity_jitter > 0)
          for (int k = 0; k < 3; ++k) v[k] += rng.uniform(-velocity_jitter, velocity_jitter);
        sink.add(species, p, radius, v, Vec3::Zero(), false, o.path(),
                 "lattice site (" + std::to_string(ix) + ", " + std::to_string(iy) + ", " + std::to_string(iz) + ")");
      }
    }
  }
}

/// Spatial hash of the spheres placed so far, for the overlap test of random
/// sequential insertion. Bins live in the cell's fractional coordinates so
/// periodic images are found by wrapping bin indices.
class OverlapGrid {
 public:
  OverlapGrid(const Domain& domain, double max_radius_m) : domain_(domain), inverse_cell_(domain.cell_m.inverse()) {
    for (int k = 0; k < 3; ++k) {
      // A bin at least one diameter wide across its faces, so the 27 around a
      // sphere hold every sphere it could touch.
      const double bins = std::floor(domain.width(k) / (2 * max_radius_m));
      bins_[k] = static_cast<std::int64_t>(std::clamp(bins, 1.0, 1.0e6));
    }
  }

  void insert(const Vec3& position_m, double radius_m) {
    cells_[key(bin_of(position_m))].push_back(static_cast<std::uint32_t>(x_.size()));
    x_.push_back(position_m);
    r_.push_back(radius_m);
  }

  bool overlaps(const Vec3& position_m, double radius_m) const {
    const auto b = bin_of(position_m);
    const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          std::array<std::int64_t, 3> n = {b[0] + dx, b[1] + dy, b[2] + dz};
          bool valid = true;
          for (int k = 0; k < 3; ++k) {
            if (domain_.periodic[k]) n[k] = ((n[k] % bins_[k]) + bins_[k]) % bins_[k];
            else if (n[k] < 0 || n[k] >= bins_[k]) valid = false;
          }
          if (!valid) continue;
          const auto it = cells_.find(key(n));
          if (it == cells_.end()) continue;
          for (std::uint32_t other : it->second) {
            Vec3 ds = inverse_cell_ * (x_[other] - domain_.origin_m) - s;
            for (int k = 0; k < 3; ++k)
              if (domain_.periodic[k]) ds[k] -= std::round(ds[k]);  // nearest image
            const double reach = radius_m + r_[other];
            if ((domain_.cell_m * ds).squaredNorm() < reach * reach) return true;
          }
        }
    return false;
  }

 private:
  std::array<std::int64_t, 3> bin_of(const Vec3& position_m) const {
    const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
    std::array<std::int64_t, 3> b;
    for (int k = 0; k < 3; ++k) {
      const double wrapped = domain_.periodic[k] ? s[k] - std::floor(s[k]) : s[k];
      b[k] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(wrapped * bins_[k])), 0, bins_[k] - 1);
    }
    return b;
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& b) {
    return (static_cast<std::uint64_t>(b[0]) << 42) | (static_cast<std::uint64_t>(b[1]) << 21) |
           static_cast<std::uint64_t>(b[2]);
  }

  const Domain& domain_;
  Mat3 inverse_cell_;
  std::array<std::int64_t, 3> bins_{};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
  std::vector<Vec3> x_;
  std::vector<double> r_;
};

/// Attempts per sphere before random insertion gives up (the region is full).
constexpr std::uint64_t kInsertionAttemptsPerSphere = 1000;

void generate_random(const Obj& o, const SpeciesTable& table, ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  double r_min = 0, r_max = 0;
  if (o.has("radius_m")) {
    if (o.has("radius_min_m") || o.has("radius_max_m"))
      o.fail(o.path(), "give \"radius_m\" or \"radius_min_m\" and \"radius_max_m\", not both");
    r_min = r_max = o.number("radius_m", positive("the radius"));
  } else {
    if (!o.has("radius_min_m") || !o.has("radius_max_m"))
      o.fail(o.path(), "give \"radius_m\" or both \"radius_min_m\" and \"radius_max_m\"");
    r_min = o.number("radius_min_m", positive("the smallest radius"));
    r_max = o.number("radius_max_m", positive("the largest radius"));
    if (r_max < r_min)
      o.fail(o.at("radius_max_m"), format_number(r_max) + " is not allowed; radius_max_m must be >= radius_min_m = " +
                                       format_number(r_min));
  }
  const std::uint64_t count = o.whole("count", 0, "the count");
  const Vec3 lo = o.vec3("region_min_m", any_finite("each coordinate"));
  const Vec3 hi = o.vec3("region_max_m", any_finite("each coordinate"));
  for (int k = 0; k < 3; ++k) {
    if (hi[k] - lo[k] < 2 * r_max)
      o.fail(o.at("region_max_m"), "the region is " + format_number(hi[k] - lo[k]) + " m wide along " + kAxisNames[k] +
                                       ", less than the largest diameter " + format_number(2 * r_max) + " m");
  }
  const bool no_overlap = o.boolean("no_overlap", true);
  UniformSampler rng(o.whole("seed", 1, 0, "the seed"));

  // Overlaps are avoided with every sphere already in the scene, from any generator.
  const ParticleArrays& existing = sink.particles();
  double largest = r_max;
  for (double r : existing.radius_m) largest = std::max(largest, r);
  OverlapGrid grid(sink.domain(), largest);
  if (no_overlap)
    for (std::size_t i = 0; i < existing.size(); ++i) grid.insert(existing.position(i), existing.radius_m[i]);

  std::uint64_t attempts = 0;
  for (std::uint64_t placed = 0; placed < count;) {
    if (attempts++ >= kInsertionAttemptsPerSphere * count)
      o.fail(o.path(), "placed only " + std::to_string(placed) + " of " + std::to_string(count) +
                           " spheres without overlap after " + std::to_string(attempts - 1) +
                           " attempts; enlarge the region or lower \"count\"");
    // Draw order per attempt: radius (polydisperse only), then x, y, z.
    const double r = r_max > r_min ? rng.uniform(r_min, r_max) : r_min;
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(lo[k] + r, hi[k] - r);
    p = sink.place_in_domain(p, o.path(),
                             "random sphere " + std::to_string(placed) + "; the region must lie inside the domain");
    if (no_overlap && grid.overlaps(p, r)) continue;
    if (no_overlap) grid.insert(p, r);
    sink.add_placed(species, p, r, Vec3::Zero(), Vec3::Zero(), false);
    ++placed;
  }
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

/// Numbers of one CSV line, or false if some field is not a number.
bool parse_csv_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::stringstream fields(line);
  std::string field;
  while (std::getline(fields, field, ',')) {
    const std::string t = trim(field);
    double v = 0;
    const auto result = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || result.ec != std::errc() || result.ptr != t.data() + t.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return true;
}

void generate_from_file(const Obj& o, const SpeciesTable& table, const std::filesystem::path& base_dir,
                        ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  const std::string name = o.string("path");
  const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                                : base_dir / name;
  std::ifstream in(path);
  if (!in) o.fail(o.at("path"), "cannot open particle file \"" + path.string() + "\"");
  std::string line;
  std::vector<double> v;
  bool first_data_line = true;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = name + " line " + std::to_string(line_no);
    if (!parse_csv_numbers(t, v)) {
      // The first line may be a header such as "x_m,y_m,z_m,radius_m".
      if (first_data_line) {
        first_data_line = false;
        continue;
      }
      o.fail(o.at("path"), where + ": \"" + t + "\" is not a row of numbers x_m,y_m,z_m,radius_m[,vx,vy,vz]");
    }
    first_data_line = false;
    if (v.size() != 4 && v.size() != 7)
      o.fail(o.at("path"), where + ": expected 4 or 7 numbers (x_m,y_m,z_m,radius_m[,vx,vy,vz]), got " +
                               std::to_string(v.size()));
    if (!(v[3] > 0))
      o.fail(o.at("path"), where + ": radius " + format_number(v[3]) + " is not allowed; the radius must be > 0");
    const Vec3 velocity = v.size() == 7 ? Vec3(v[4], v[5], v[6]) : Vec3::Zero();
    sink.add(species, Vec3(v[0], v[1], v[2]), v[3], velocity, Vec3::Zero(), false, o.at("path"), where);
  }
}

void generate_list(const Obj& generator, const json& list, const SpeciesTable& table, ParticleSink& sink) {
  const std::string list_path = generator.at("list");
  if (!list.is_array()) generator.fail(list_path, "expected an array of particles, got " + list.dump());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Obj o(generator.file(), list[k], list_path + "/" + std::to_string(k),
                {"species", "position_m", "radius_m", "velocity_m_s", "angular_velocity_rad_s", "fixed"}, "a particle");
    const std::uint16_t species = table.lookup(o, "species");
    const Vec3 position = o.vec3("position_m", any_finite("each coordinate"));
    const double radius = o.number("radius_m", positive("the radius"));
    const Vec3 velocity = o.vec3("velocity_m_s", Vec3::Zero(), any_finite("each component"));
    const Vec3 spin = o.vec3("angular_velocity_rad_s", Vec3::Zero(), any_finite("each component"));
    const bool fixed = o.boolean("fixed", false);
    sink.add(species, position, radius, velocity, spin, fixed, o.at("position_m"), "list entry " + std::to_string(k));
  }
}

void read_particles(const Obj& root, const SpeciesTable& table, const std::filesystem::path& base_dir,
                    SimState& state) {
  const json& generators = root.array("particles");
  ParticleSink sink(root.file(), table, state.domain, state.particles);
  for (std::size_t k = 0; k < generators.size(); ++k) {
    const std::string path = root.at("particles") + "/" + std::to_string(k);
    const json& g = generators[k];
    if (!g.is_object() || g.size() != 1)
      throw InputError(root.file(), path,
                       "a generator is an object with exactly one key: \"lattice\", \"random\", \"file\" or \"list\"; "
                       "got " + g.dump());
    const Obj holder(root.file(), g, path, {"lattice", "random", "file", "list"}, "a particle generator");
    if (holder.has("lattice")) {
      generate_lattice(holder.object("lattice",
                                     {"species", "radius_m", "origin_m", "spacing_m", "counts", "max_count",
                                      "jitter_m", "velocity_m_s", "velocity_jitter_m_s", "seed"},
                                     "a lattice generator"),
                       table, sink);
    } else if (holder.has("random")) {
      generate_random(holder.object("random",
                                    {"species", "radius_m", "radius_min_m", "radius_max_m", "count", "region_min_m",
                                     "region_max_m", "seed", "no_overlap"},
                                    "a random generator"),
                      table, sink);
    } else if (holder.has("file")) {
      generate_from_file(holder.object("file", {"path", "species"}, "a file generator"), table, base_dir, sink);
    } else {
      generate_list(holder, holder.get("list"), table, sink);
    }
  }
  if (state.particles.size() == 0)
    root.fail(root.at("particles"), "the generators made no particles; a scene needs at least one");
  if (state.particles.size() > std::numeric_limits<ParticleId>::max())
    root.fail(root.at("particles"), "too many particles for 32-bit ids");
}

// ---------------------------------------------------------------------------
// Integration, run length and output

void read_integration(const Obj& root, SimModel& model) {
  // Defaults are the SimModel's own, so they live in one place (simulation.hpp).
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
  run.duration_s = root.number("duration_s", 0.0, positive("the duration"));
  run.steps = root.whole("steps", 0, 0, "steps");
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
  return static_cast<std::uint64_t>(std::ceil(duration_s / dt_s - 1e-9));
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
  scene.model.pair_coefficients = read_pairs(root, table);
  scene.model.law = read_contact_law(root);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source, "", "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(source, "", "cannot read the scene file");
  return parse_scene(text.str(), source, path.parent_path());
}

}  // namespace soilunit
