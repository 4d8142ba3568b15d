#include "io/json_reader.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>

#include "core/coefficients.hpp"
#include "io/dialect_reader.hpp"

namespace soilunit::config {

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

// ---------------------------------------------------------------------------
// Strict parsing: JSON errors with their byte position, duplicate keys rejected

std::string read_input_file(const std::filesystem::path& path, const char* what) {
  const std::string file = path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(file, "", std::string("is a directory, not a ") + what + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, "", std::string("cannot open the ") + what + " file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file, "", std::string("cannot read the ") + what + " file");
  return text.str();
}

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
  } catch (const json::exception& e) {
    // A number past a double ("1e999": out_of_range.406) and the like.
    std::string detail = e.what();
    if (const auto close = detail.find("] "); detail.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      detail = detail.substr(close + 2);
    throw InputError(file, "", "malformed JSON: " + detail + " (numbers must fit a double)");
  }
}

// ---------------------------------------------------------------------------
// Species and pair coefficients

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

/// Keys of a pair entry (the coefficient table's); pair_defaults takes the
/// same without "species".
Keys pair_keys(bool with_species) {
  Keys keys;
  if (with_species) keys.push_back("species");
  for (const PairCoefficientInfo& info : pair_coefficient_table()) keys.push_back(info.key);
  return keys;
}

std::pair<std::size_t, std::size_t> pair_species(const Obj& o, const SpeciesTable& table) {
  o.require("species");
  const json& names = o.get("species");
  if (!names.is_array() || names.size() != 2)
    o.fail(o.at("species"), "expected two species names [\"A\", \"B\"], got " + names.dump());
  return {table.lookup_name(o, names[0], o.at("species") + "/0"), table.lookup_name(o, names[1], o.at("species") + "/1")};
}

/// Reads the coefficient keys of a pair object; keys it leaves out keep their value in c.
PairCoefficients read_coefficients(const Obj& o, PairCoefficients c) {
  for (const PairCoefficientInfo& info : pair_coefficient_table()) {
    const AllowedValues& a = info.allowed;
    double& value = c.*info.member;
    value = o.number(info.key, value, Range{info.quantity, a.lo, a.hi, a.lo_closed, a.hi_closed});
    if (a.nonzero && value == 0 && o.has(info.key))
      o.fail(o.at(info.key), "0 is not allowed; " + allowed_message(info));
  }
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
      const auto [a, b] = pair_species(o, table);
      const json& names = o.get("species");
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
  // The dialect decides which keys the rest may hold, so it is read first.
  const json& given = root.get("contact_law");
  const json dialect = given.is_object() && given.contains("dialect") ? given["dialect"] : json("lsdyna");
  if (!(dialect == "lsdyna" || dialect == "lammps" || dialect == "liggghts"))
    root.fail(root.at("contact_law") + "/dialect", dialect.dump() +
                                                       " is not allowed; dialect must be \"lsdyna\" (the default), "
                                                       "\"lammps\" or \"liggghts\"");
  if (dialect != "lsdyna") {
    law.dialect = dialect == "lammps" ? Dialect::kLammps : Dialect::kLiggghts;
    const char* limit_key = law.dialect == Dialect::kLammps ? "limit_damping" : "limitForce";
    const Obj o = root.object("contact_law", {"dialect", "normal", "damping", "tangential", "rolling", limit_key},
                              law.dialect == Dialect::kLammps ? "contact_law (lammps dialect)"
                                                              : "contact_law (liggghts dialect)");
    law.sub_models = read_sub_model_choice(o, law.dialect);
    return law;
  }
  const Obj o = root.object("contact_law", {"dialect", "normal", "friction_combination", "clamp_normal_force"},
                            "contact_law (lsdyna dialect)");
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

}  // namespace soilunit::config
