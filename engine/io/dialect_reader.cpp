#include "io/dialect_reader.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "contact/submodels/registry.hpp"

namespace soilunit::config {
namespace {

using contact::SubModelKind;

constexpr std::array<SubModelKind, 4> kKinds{SubModelKind::kNormal, SubModelKind::kDamping, SubModelKind::kTangential,
                                             SubModelKind::kRolling};

/// A parameter of the chosen sub-models and where its value goes.
struct Slot {
  const contact::SubModelParameter* parameter;
  const char* model;
  std::size_t kind_slot;  ///< 0 normal, 1 tangential, 2 rolling
  std::size_t index;
};

std::vector<Slot> slots_of(const ContactLawOptions& law) {
  std::vector<Slot> slots;
  const std::array<SubModelKind, 3> kinds{SubModelKind::kNormal, SubModelKind::kTangential, SubModelKind::kRolling};
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const contact::SubModelInfo& info = contact::chosen_sub_model(law.dialect, law.sub_models, kinds[k]);
    for (std::size_t q = 0; q < info.parameters.size(); ++q) slots.push_back({&info.parameters[q], info.name, k, q});
  }
  return slots;
}

Keys keys_of(const std::vector<Slot>& slots, bool with_species) {
  Keys keys;
  if (with_species) keys.push_back("species");
  for (const Slot& s : slots) keys.push_back(s.parameter->key);
  return keys;
}

double& value_at(DialectPairParameters& p, const Slot& s) {
  return s.kind_slot == 0 ? p.normal[s.index] : s.kind_slot == 1 ? p.tangential[s.index] : p.rolling[s.index];
}

/// What a pair's object gives, over what it inherits; `given` marks the keys set.
struct PartialPair {
  DialectPairParameters values;
  std::vector<bool> given;
};

PartialPair read_partial(const Obj& o, const std::vector<Slot>& slots, PartialPair base) {
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const contact::SubModelParameter& p = *slots[k].parameter;
    if (!o.has(p.key)) continue;
    const AllowedValues& a = p.allowed;
    const std::string quantity = std::string(p.quantity) + " of " + slots[k].model + " [" + p.unit + "]";
    value_at(base.values, slots[k]) =
        o.number(p.key, Range{quantity.c_str(), a.lo, a.hi, a.lo_closed, a.hi_closed});
    base.given[k] = true;
  }
  return base;
}

DialectPairParameters complete(const Obj& o, const std::vector<Slot>& slots, const PartialPair& pair,
                               const std::string& which) {
  for (std::size_t k = 0; k < slots.size(); ++k)
    if (!pair.given[k])
      o.fail(o.path(), which + " has no \"" + slots[k].parameter->key + "\" (" + slots[k].parameter->quantity +
                           " of " + slots[k].model + ", " + slots[k].parameter->unit +
                           "); give it in the pair or in pair_defaults");
  return pair.values;
}

}  // namespace

SubModelChoice read_sub_model_choice(const Obj& law, Dialect dialect) {
  SubModelChoice choice;
  // The engines' own defaults (LAMMPS requires a tangential model; history is its usual one).
  const std::array<const char*, 4> defaults =
      dialect == Dialect::kLammps ? std::array<const char*, 4>{"hooke", "viscoelastic", "linear_history", "none"}
                                  : std::array<const char*, 4>{"hooke/stiffness", "mass_scaled", "history", "none"};
  std::array<std::uint8_t*, 4> slots{&choice.normal, &choice.damping, &choice.tangential, &choice.rolling};
  for (std::size_t k = 0; k < kKinds.size(); ++k) {
    const char* key = contact::kind_name(kKinds[k]);
    const std::string name = law.string(key, defaults[k]);
    const int index = contact::find_sub_model(dialect, kKinds[k], name);
    if (index < 0)
      law.fail(law.at(key), "\"" + name + "\" is not a " + key + " model of the " + contact::dialect_name(dialect) +
                                " dialect; allowed: " + contact::sub_model_names(dialect, kKinds[k]));
    *slots[k] = std::uint8_t(index);
  }
  choice.limit_damping = law.boolean(dialect == Dialect::kLammps ? "limit_damping" : "limitForce", false);
  return choice;
}

std::vector<DialectPairParameters> read_dialect_pairs(const Obj& root, const SpeciesTable& table,
                                                      const ContactLawOptions& law) {
  const std::vector<Slot> slots = slots_of(law);
  const std::size_t n = table.species.size();
  const PartialPair none{{}, std::vector<bool>(slots.size(), false)};
  PartialPair defaults = none;
  std::optional<Obj> defaults_obj;
  if (root.has("pair_defaults")) {
    defaults_obj.emplace(root.object("pair_defaults", keys_of(slots, false), "pair_defaults"));
    defaults = read_partial(*defaults_obj, slots, none);
  }
  std::vector<DialectPairParameters> matrix(n * n);
  std::vector<bool> given(n * n, false);
  if (root.has("pairs")) {
    const json& list = root.array("pairs");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Obj o(root.file(), list[k], root.at("pairs") + "/" + std::to_string(k), keys_of(slots, true), "a pair");
      const auto [a, b] = pair_species(o, table);
      const json& names = o.get("species");
      if (given[a * n + b]) o.fail(o.at("species"), "the pair " + names.dump() + " is already given");
      const DialectPairParameters p = complete(o, slots, read_partial(o, slots, defaults), "the pair " + names.dump());
      matrix[a * n + b] = matrix[b * n + a] = p;
      given[a * n + b] = given[b * n + a] = true;
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (given[a * n + a]) continue;
    const std::string which = "the pair [\"" + table.species[a].name + "\", \"" + table.species[a].name +
                              "\"] (not listed, so pair_defaults)";
    matrix[a * n + a] = complete(defaults_obj ? *defaults_obj : root, slots, defaults, which);
  }
  // An unlike pair not listed: the geometric mean of the two self pairs, as
  // LAMMPS's pair granular mixes (init_one, mix_geom) every coefficient of
  // the hooke and hertz models.
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (given[a * n + b]) continue;
      DialectPairParameters mixed;
      for (const Slot& slot : slots)
        value_at(mixed, slot) = std::sqrt(value_at(matrix[a * n + a], slot) * value_at(matrix[b * n + b], slot));
      matrix[a * n + b] = matrix[b * n + a] = mixed;
    }
  return matrix;
}

}  // namespace soilunit::config
