// Checked reading of JSON input files (scenes, lab-test configs, targets).
//
// Every reader in soilunit checks at the boundary, once: each object lists the
// keys it may hold (a misspelt key fails with its JSON pointer), each number is
// range checked, and each failure is an InputError naming the file, the key
// path, the value and what is allowed. Scene files and lab configs share these
// helpers so species and pair coefficients read the same everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/materials.hpp"
#include "core/types.hpp"

namespace soilunit::config {

using json = nlohmann::json;
using Keys = std::vector<std::string_view>;

/// Shortest text that reads back to the same double (so messages quote exactly
/// the value the engine saw).
std::string format_number(double value);
std::string format_vec3(const Vec3& v);
/// JSON pointer token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string pointer_token(std::string_view key);
std::string join(const std::vector<std::string>& items);

inline const char* const kAxisNames[3] = {"x", "y", "z"};

/// An allowed range, with the message that names it.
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

inline Range positive(const char* q) { return {q, 0.0, std::numeric_limits<double>::infinity(), false, true}; }
inline Range non_negative(const char* q) { return {q, 0.0}; }
inline Range any_finite(const char* q) { return {q}; }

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
  /// As above, at most `max` (a count past any machine, or a budget that
  /// would overflow the optimizer's int, is refused here, not wrapped later).
  std::uint64_t whole(const char* key, std::uint64_t fallback, std::uint64_t min, std::uint64_t max,
                      const char* quantity) const {
    return has(key) ? checked_whole(get(key), at(key), min, quantity, max) : fallback;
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

  std::uint64_t checked_whole(const json& v, const std::string& path, std::uint64_t min, const char* quantity,
                              std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
    const std::string rule = std::string(quantity) + " must be a whole number >= " + std::to_string(min) +
                             (max < std::numeric_limits<std::uint64_t>::max() ? " and <= " + std::to_string(max) : "");
    if (!v.is_number_unsigned()) fail(path, v.dump() + " is not allowed; " + rule);
    const std::uint64_t n = v.get<std::uint64_t>();
    if (n < min || n > max) fail(path, v.dump() + " is not allowed; " + rule);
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

/// Parses JSON text; malformed JSON and duplicate keys are InputErrors with
/// their position or JSON pointer.
json parse_strict(const std::string& text, const std::string& file);

/// The whole of an input file; what = "scene", "target", ... for the message
/// (InputError naming the file when it is missing, a directory or unreadable).
std::string read_input_file(const std::filesystem::path& path, const char* what);

/// Species by name, as declared in a file's "species" array.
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

/// Reads root["species"]: name, density_kg_m3, youngs_modulus_Pa, poisson_ratio.
SpeciesTable read_species(const Obj& root);
/// Keys of a pair entry; with_species adds "species" (the pair's two names).
Keys pair_keys(bool with_species);
/// The two species a pair entry names in its "species": ["A", "B"].
std::pair<std::size_t, std::size_t> pair_species(const Obj& o, const SpeciesTable& table);
/// Reads the coefficient keys of a pair object; keys it leaves out keep their value in c.
PairCoefficients read_coefficients(const Obj& o, PairCoefficients c);
/// Reads root["pair_defaults"] and root["pairs"]; unlike pairs left out are mixed.
std::vector<PairCoefficients> read_pairs(const Obj& root, const SpeciesTable& table);
/// Reads root["contact_law"] (optional).
ContactLawOptions read_contact_law(const Obj& root);

}  // namespace soilunit::config
