#include "export/library_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "contact/dialect_conversion.hpp"
#include "contact/relations.hpp"
#include "contact/submodels/registry.hpp"
#include "core/coefficients.hpp"
#include "core/types.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

std::string num(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) {
    std::ostringstream out;
    out.precision(17);
    out << v.get<double>();
    return out.str();
  }
  if (v.is_array()) {
    std::string s;
    for (const json& x : v) s += (s.empty() ? "" : ";") + num(x);
    return s;
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string short_num(const json& v, const char* format = "%.3g") {
  if (!v.is_number()) return v.is_array() ? [&] {
    std::string s;
    for (const json& x : v) s += (s.empty() ? "" : " / ") + short_num(x, format);
    return s;
  }()
                                          : "-";
  char b[64];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}

const json& field(const json& row, const char* key) {
  static const json null = nullptr;
  return row.contains(key) ? row[key] : null;
}

/// Scalar columns of the csv, in Table 3.4.4.1 order (the contact
/// coefficients as the coefficient table orders them, those the report's
/// table lacks at the end); q columns follow per confinement.
std::vector<std::string> scalar_columns() {
  std::vector<std::string> columns = {"density_state", "psd", "radius_1_m", "radius_2_m", "n_spheres", "n_1", "n_2",
                                      "void_ratio", "numerical_mass_density_kg_m3", "relative_density_pct",
                                      "particle_density_kg_m3", "young_1_Pa", "young_2_Pa", "poisson_1", "poisson_2"};
  std::vector<std::string> absent_from_report;
  for (const PairCoefficientInfo* info : pair_coefficients_in_row_order())
    (info->report_line > 0 ? columns : absent_from_report).push_back(info->row_key);
  for (const char* c : {"phi_peak_deg", "phi_secant_deg", "phi_cv_deg", "psi_max_deg"}) columns.push_back(c);
  columns.insert(columns.end(), absent_from_report.begin(), absent_from_report.end());
  return columns;
}
const std::vector<std::string> kScalarColumns = scalar_columns();

/// The engine dialect a row was calibrated in ("lsdyna" for the report's
/// law, also for rows older than the contact_law field).
std::string row_dialect(const json& r) {
  return r.contains("contact_law") && r["contact_law"].is_object() ? r["contact_law"].value("dialect", "lsdyna")
                                                                   : std::string("lsdyna");
}

/// Refuses a row whose law is another engine's: the report's cards and the
/// conversions below take the report's coefficients.
void require_report_law(const library::SoilUnitRecord& u, const char* format) {
  const std::string d = row_dialect(u.row);
  if (d != "lsdyna")
    throw std::invalid_argument("soil unit " + std::to_string(u.id) + " was calibrated in the " + d +
                                " dialect: its law has no " + format + " form here; export it with --format " + d +
                                " (or --deck)");
}

/// pair_coeff lines of a row calibrated in the lammps dialect: its own
/// sub-models and parameters per type pair, in pair granular's order.
std::string lammps_dialect_row(const library::SoilUnitRecord& u) {
  const json& r = u.row;
  const json& law = r["contact_law"];
  const json& pairs = r.value("dialect_pairs", json::array());
  const std::size_t n = std::size_t(std::llround(std::sqrt(double(pairs.size()))));
  if (n == 0 || n * n != pairs.size())
    throw std::invalid_argument("soil unit " + std::to_string(u.id) + ": its dialect_pairs hold " +
                                std::to_string(pairs.size()) + " pairs, not a species count squared");
  std::ostringstream out;
  out << "# soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << ", "
      << r.value("psd", "?") << "\n# calibrated in soilunit's lammps dialect: LAMMPS's own law, written as it is\n"
      << "pair_style granular\n";
  using contact::SubModelKind;
  const std::pair<SubModelKind, const char*> kinds[] = {{SubModelKind::kNormal, "normal"},
                                                        {SubModelKind::kDamping, "damping"},
                                                        {SubModelKind::kTangential, "tangential"},
                                                        {SubModelKind::kRolling, "rolling"}};
  char b[64];
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t c = a; c < n; ++c) {
      const json& p = pairs[a * n + c];
      out << "pair_coeff " << a + 1 << " " << c + 1;
      for (const auto& [kind, word] : kinds) {
        const std::string name = law.value(word, "none");
        const int k = contact::find_sub_model(Dialect::kLammps, kind, name);
        if (k < 0)
          throw std::invalid_argument("soil unit " + std::to_string(u.id) + ": " + word + " model \"" + name +
                                      "\" is not a lammps sub-model");
        if (kind == SubModelKind::kRolling && name == "none") continue;
        out << (kind == SubModelKind::kNormal ? " " : std::string(" ") + word + " ") << name;
        for (const contact::SubModelParameter& q :
             contact::registered_sub_models(Dialect::kLammps, kind)[std::size_t(k)].parameters) {
          if (!p.contains(q.key) || !p[q.key].is_number())
            throw std::invalid_argument("soil unit " + std::to_string(u.id) + ", type pair " + std::to_string(a + 1) +
                                        "-" + std::to_string(c + 1) + ": dialect_pairs has no " + q.key + " for " +
                                        name);
          std::snprintf(b, sizeof b, " %.17g", p[q.key].get<double>());
          out << b;
        }
      }
      if (law.value("limit_damping", false)) out << " limit_damping";
      out << "\n";
    }
  return out.str();
}

std::string csv(const std::vector<library::SoilUnitRecord>& units) {
  std::ostringstream out;
  const std::vector<std::string> cols = csv_columns();
  for (std::size_t k = 0; k < cols.size(); ++k) out << (k ? "," : "") << cols[k];
  out << '\n';
  for (const library::SoilUnitRecord& u : units) {
    out << u.id << ',' << u.source;
    for (const std::string& c : kScalarColumns) out << ',' << num(field(u.row, c.c_str()));
    for (const char* q : {"q_peak_Pa", "q_ultimate_Pa"})
      for (const char* s : {"70000", "140000"}) out << ',' << (u.row.contains(q) ? num(field(u.row[q], s)) : "");
    // A dialect row's report columns are empty: its law says why (its parameters: export --format json).
    out << ',' << row_dialect(u.row);
    out << '\n';
  }
  return out.str();
}

std::string markdown(const std::vector<library::SoilUnitRecord>& units, const CrosscheckIndex& crosschecks,
                     const FullSizeIndex& full_size) {
  // Table 3.4.4.1 layout: one column per soil unit, one row per property.
  std::ostringstream out;
  out << "| property |";
  for (const auto& u : units) out << " " << u.row.value("density_state", "?") << " (" << u.source << " #" << u.id << ") |";
  out << "\n|---|";
  for (std::size_t k = 0; k < units.size(); ++k) out << "---|";
  out << '\n';
  struct Line {
    const char* label;
    std::function<std::string(const json&)> value;
  };
  auto scalar = [](const char* key, const char* format) {
    return [key, format](const json& r) { return short_num(field(r, key), format); };
  };
  auto q = [](const char* key, const char* s) {
    return [key, s](const json& r) {
      return r.contains(key) && r[key].contains(s) && r[key][s].is_number() ? short_num(r[key][s].get<double>() / 1e3, "%.1f")
                                                                              : std::string("-");
    };
  };
  std::vector<Line> lines = {
      {"contact law (engine dialect)", [](const json& r) { return row_dialect(r); }},
      {"PSD", [](const json& r) { return r.value("psd", "-"); }},
      {"R1 / R2 [mm]", [](const json& r) {
         if (!field(r, "radius_1_m").is_number()) return std::string("-");  // a row without it prints, not throws
         std::string s = short_num(json(field(r, "radius_1_m").get<double>() * 1e3), "%.2f");
         if (field(r, "radius_2_m").is_number()) s += " / " + short_num(json(r["radius_2_m"].get<double>() * 1e3), "%.2f");
         return s;
       }},
      {"number of spheres", scalar("n_spheres", "%.0f")},
      {"void ratio e", scalar("void_ratio", "%.3f")},
      {"numerical mass density [kg/m3]", scalar("numerical_mass_density_kg_m3", "%.0f")},
      {"relative density D_rel [%]", scalar("relative_density_pct", "%.1f")},
      {"particle density [kg/m3]", scalar("particle_density_kg_m3", "%.0f")},
      {"Young's modulus E1 / E2 [MPa]", [](const json& r) {
         if (!field(r, "young_1_Pa").is_number()) return std::string("-");
         std::string s = short_num(json(field(r, "young_1_Pa").get<double>() / 1e6), "%.1f");
         if (field(r, "young_2_Pa").is_number()) s += " / " + short_num(json(r["young_2_Pa"].get<double>() / 1e6), "%.1f");
         return s;
       }},
      {"Poisson's ratio", scalar("poisson_1", "%.2f")},
  };
  // The contact coefficients, in the report table's order, from the coefficient table.
  for (const PairCoefficientInfo* info : pair_coefficients_in_row_order())
    if (info->report_line > 0)
      lines.push_back({info->report_label, [key = info->row_key](const json& r) { return short_num(field(r, key)); }});
  // A per-confinement property with its seed-to-seed spread ("45.3 +- 2.1"), in `scale` units.
  auto at_confinement = [](const char* key, const char* s, double scale, const char* format) {
    return [key, s, scale, format](const json& r) {
      if (!r.contains("by_confinement") || !r["by_confinement"].contains(s) || !r["by_confinement"][s].contains(key) ||
          !r["by_confinement"][s][key].is_number())
        return std::string("-");
      std::string cell = short_num(json(r["by_confinement"][s][key].get<double>() / scale), format);
      const std::string spread_key = std::string(key) + "@" + s;
      if (r.contains("uncertainty_std") && r["uncertainty_std"].contains(spread_key) &&
          r["uncertainty_std"][spread_key].is_number())
        cell += " ± " + short_num(json(r["uncertainty_std"][spread_key].get<double>() / scale), format);
      return cell;
    };
  };
  const std::vector<Line> strength = {
      {"peak shear strength q at 70 kPa [kPa]", q("q_peak_Pa", "70000")},
      {"peak shear strength q at 140 kPa [kPa]", q("q_peak_Pa", "140000")},
      {"ultimate shear strength q at 70 kPa [kPa]", q("q_ultimate_Pa", "70000")},
      {"ultimate shear strength q at 140 kPa [kPa]", q("q_ultimate_Pa", "140000")},
      {"peak friction angle [deg]", scalar("phi_peak_deg", "%.1f")},
      {"secant friction angle [deg]", scalar("phi_secant_deg", "%.1f")},
      {"constant-volume friction angle [deg]", scalar("phi_cv_deg", "%.1f")},
      {"peak dilation angle [deg]", scalar("psi_max_deg", "%.1f")},
      {"secant stiffness E50 at 70 kPa [MPa]", at_confinement("E50_Pa", "70000", 1e6, "%.1f")},
      {"secant stiffness E50 at 140 kPa [MPa]", at_confinement("E50_Pa", "140000", 1e6, "%.1f")},
      {"small-strain Poisson's ratio at 70 kPa", at_confinement("poisson_ratio", "70000", 1, "%.2f")},
      {"small-strain Poisson's ratio at 140 kPa", at_confinement("poisson_ratio", "140000", 1, "%.2f")},
  };
  lines.insert(lines.end(), strength.begin(), strength.end());
  for (const Line& l : lines) {
    out << "| " << l.label << " |";
    for (const auto& u : units) out << " " << l.value(u.row) << " |";
    out << '\n';
  }
  // The latest full-size check (soilunit fullsize): the row's parameters on the report's REV.
  out << "| full-size REV check |";
  for (const auto& u : units) {
    const auto it = full_size.find(u.id);
    std::string cell = "-";
    if (it != full_size.end() && !it->second.empty()) {
      const library::FullSizeCheckRecord& c = it->second.back();
      char b[160];
      std::snprintf(b, sizeof b, "%lld spheres: phi_peak %.1f deg (%+.2f)", static_cast<long long>(c.particles),
                    c.phi_peak_deg, c.delta_phi_peak_deg);
      cell = b;
    }
    out << " " << cell << " |";
  }
  out << '\n';
  // The latest cross-check of each engine (soilunit crosscheck).
  out << "| verified in another engine |";
  for (const auto& u : units) {
    const auto it = crosschecks.find(u.id);
    std::map<std::string, const library::CrosscheckRecord*> latest;
    if (it != crosschecks.end())
      for (const library::CrosscheckRecord& c : it->second) latest[c.engine] = &c;
    std::string cell;
    for (const auto& [engine, c] : latest) cell += (cell.empty() ? "" : "; ") + library::crosscheck_summary(*c);
    out << " " << (cell.empty() ? "-" : cell) << " |";
  }
  out << '\n';
  return out.str();
}

double at_or(const json& row, const char* key, std::size_t k, double fallback) {
  const json& v = field(row, key);
  if (v.is_array() && k < v.size() && v[k].is_number()) return v[k].get<double>();
  if (v.is_number()) return v.get<double>();
  return fallback;
}

std::string lsdyna(const std::vector<library::SoilUnitRecord>& units) {
  std::ostringstream out;
  char b[256];
  for (const auto& u : units) {
    require_report_law(u, "LS-DYNA");
    const json& r = u.row;
    out << "$ soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << ", "
        << r.value("psd", "?") << "\n"
        << "$ FRIC = sliding + jamming (LS-DYNA has one sliding coefficient; soilunit's additive rule).\n"
        << "$ Per-species friction beyond species 1 has no field here: LS-DYNA takes one value per model.\n"
        << "*CONTROL_DISCRETE_ELEMENT\n"
        << "$    NDAMP     TDAMP      FRIC     FRICR     NORMK    SHEARK\n";
    const double fric = at_or(r, "sliding_friction", 0, 0) + at_or(r, "shear_jamming", 0, 0);
    std::snprintf(b, sizeof b, "%10.4g%10.4g%10.4g%10.4g%10.4g%10.4g\n", r.value("ndamp", 0.0), r.value("tdamp", 0.0),
                  fric, at_or(r, "rolling_friction", 0, 0), r.value("normk", 1.0), r.value("sheark", 2.0 / 7));
    out << b;
    for (int s = 1; s <= 2; ++s) {
      const char* young = s == 1 ? "young_1_Pa" : "young_2_Pa";
      const char* poisson = s == 1 ? "poisson_1" : "poisson_2";
      if (!field(r, young).is_number()) continue;
      out << "*MAT_ELASTIC\n$      MID        RO         E        PR\n";
      std::snprintf(b, sizeof b, "%10d%10.4g%10.4g%10.4g\n", s, r.value("particle_density_kg_m3", 2650.0),
                    r[young].get<double>(), field(r, poisson).is_number() ? r[poisson].get<double>() : 0.17);
      out << b;
    }
  }
  return out.str();
}

struct SphereType {
  double radius_m, density, young, poisson, mu_s, mu_r, mu_j;
};

std::vector<SphereType> sphere_types(const json& r) {
  std::vector<SphereType> t;
  for (int s = 0; s < 2; ++s) {
    const json& radius = field(r, s == 0 ? "radius_1_m" : "radius_2_m");
    if (!radius.is_number()) continue;
    const json& young = field(r, s == 0 ? "young_1_Pa" : "young_2_Pa");
    const json& poisson = field(r, s == 0 ? "poisson_1" : "poisson_2");
    t.push_back({radius.get<double>(), r.value("particle_density_kg_m3", 2650.0),
                 young.is_number() ? young.get<double>() : r.value("young_1_Pa", 1.724e8),
                 poisson.is_number() ? poisson.get<double>() : r.value("poisson_1", 0.17),
                 at_or(r, "sliding_friction", std::size_t(s), 0), at_or(r, "rolling_friction", std::size_t(s), 0),
                 at_or(r, "shear_jamming", std::size_t(s), 0)});
  }
  return t;
}

/// The row's coefficients for species s: a number holds for every species,
/// an array gives one per species, and a one-element array (the report's
/// table gives one value for a binary soil) holds for every species too.
PairCoefficients row_coefficients(const json& r, std::size_t s) {
  PairCoefficients c;
  for (const PairCoefficientInfo& info : pair_coefficient_table()) {
    const json& v = field(r, info.row_key);
    if (v.is_number()) c.*info.member = v.get<double>();
    else if (v.is_array() && !v.empty() && v[std::min(s, v.size() - 1)].is_number())
      c.*info.member = v[std::min(s, v.size() - 1)].get<double>();
  }
  return c;
}

/// pair_coeff lines of one soil unit in the lammps dialect: the report's
/// law converted at each type's radius (contact::lammps_equivalent_of_report,
/// docs/physics.md §8.4); unlike pairs mixed by the report's rules first.
std::string lammps(const std::vector<library::SoilUnitRecord>& units) {
  if (units.size() != 1) {
    std::string ids;
    for (const auto& u : units) ids += (ids.empty() ? "" : ", ") + std::to_string(u.id);
    throw std::invalid_argument("--format lammps writes one soil unit (a LAMMPS input has one pair_style); " +
                                std::to_string(units.size()) + " matched" +
                                (ids.empty() ? std::string() : " (ids " + ids + ")") + ": narrow the filters");
  }
  const library::SoilUnitRecord& u = units.front();
  if (row_dialect(u.row) == "lammps") return lammps_dialect_row(u);
  require_report_law(u, "LAMMPS");
  const json& r = u.row;
  const std::vector<SphereType> types = sphere_types(r);
  std::vector<PairCoefficients> own;
  bool rolling = false;
  for (std::size_t t = 0; t < types.size(); ++t) {
    own.push_back(row_coefficients(r, t));
    rolling = rolling || own.back().mu_rolling > 0;
  }
  std::ostringstream out;
  out << "# soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << ", "
      << r.value("psd", "?") << "\n"
      << "# The report's linear law in LAMMPS pair granular's terms at each type's radius (soilunit's\n"
      << "# lammps dialect, docs/physics.md 8.4): hooke k_n eta_n (velocity damping), linear_history k_t\n"
      << "# x_gamma_t mu (mu = sliding + jamming), sds k_roll 0 mu_roll, limit_damping for the clamp.\n"
      << "# Still different from soilunit's lsdyna law: the sliding velocity's lever arms (R, not R - delta/2)\n"
      << "# and k_N's dependence on each contact's radii (here one value per type pair).\n"
      << "pair_style granular\n";
  char b[512];
  for (std::size_t a = 0; a < types.size(); ++a)
    for (std::size_t c = a; c < types.size(); ++c) {
      const Species sa{"", types[a].density, types[a].young, types[a].poisson};
      const Species sc{"", types[c].density, types[c].young, types[c].poisson};
      const PairCoefficients pair = a == c ? own[a] : mix_pair_coefficients(own[a], own[c]);
      contact::LammpsEquivalent e;
      try {
        e = contact::lammps_equivalent_of_report(pair, sa, sc, types[a].radius_m, types[c].radius_m,
                                                 ContactLawOptions{});
      } catch (const std::invalid_argument& error) {
        throw std::invalid_argument("soil unit " + std::to_string(u.id) + ", type pair " + std::to_string(a + 1) +
                                    "-" + std::to_string(c + 1) + ": " + error.what());
      }
      std::snprintf(b, sizeof b, "pair_coeff %zu %zu hooke %.9g %.9g damping velocity tangential linear_history %.9g "
                    "%.9g %.9g", a + 1, c + 1, e.pair.normal[0], e.pair.normal[1], e.pair.tangential[0],
                    e.pair.tangential[1], e.pair.tangential[2]);
      out << b;
      if (rolling) {
        // sds on every pair once one rolls (pair granular mixes only like forms); mu_roll 0 resists nothing.
        std::snprintf(b, sizeof b, " rolling sds %.9g 0 %.9g", e.pair.tangential[0], pair.mu_rolling);
        out << b;
      }
      out << " limit_damping\n";
    }
  return out.str();
}

/// The per-type-pair properties of one soil unit for LIGGGHTS's pair gran
/// hooke/stiffness (soilunit's liggghts dialect): the report's law converted
/// at each type's radius (contact::liggghts_equivalent_of_report).
std::string liggghts(const std::vector<library::SoilUnitRecord>& units) {
  if (units.size() != 1)
    throw std::invalid_argument("--format liggghts writes one soil unit (its properties are global); " +
                                std::to_string(units.size()) + " matched: narrow the filters");
  const library::SoilUnitRecord& u = units.front();
  require_report_law(u, "LIGGGHTS");
  const json& r = u.row;
  const std::vector<SphereType> types = sphere_types(r);
  const std::size_t n = types.size();
  std::vector<PairCoefficients> own;
  bool rolling = false;
  for (std::size_t t = 0; t < n; ++t) {
    own.push_back(row_coefficients(r, t));
    rolling = rolling || own.back().mu_rolling > 0;
  }
  std::vector<contact::LiggghtsEquivalent> pairs(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t c = 0; c < n; ++c) {
      const Species sa{"", types[a].density, types[a].young, types[a].poisson};
      const Species sc{"", types[c].density, types[c].young, types[c].poisson};
      const PairCoefficients pair = a == c ? own[a] : mix_pair_coefficients(own[a], own[c]);
      try {
        pairs[a * n + c] = contact::liggghts_equivalent_of_report(pair, sa, sc, types[a].radius_m, types[c].radius_m,
                                                                   ContactLawOptions{});
      } catch (const std::invalid_argument& error) {
        throw std::invalid_argument("soil unit " + std::to_string(u.id) + ", type pair " + std::to_string(a + 1) +
                                    "-" + std::to_string(c + 1) + ": " + error.what());
      }
    }
  std::ostringstream out;
  out.precision(9);
  out << "# soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << ", "
      << r.value("psd", "?") << "\n"
      << "# The report's linear law in LIGGGHTS pair gran's terms at each type's radius (soilunit's liggghts\n"
      << "# dialect, docs/physics.md 8.2): hooke/stiffness kn, kt = ShearK kn, gamman = c_N / m_eff and\n"
      << "# gammat = c_T / m_eff (1/s), coefficientFriction = sliding + jamming, epsd2 with the report's rolling\n"
      << "# spring k_t R_eff^2 and cap. Still different: LIGGGHTS decides sliding on the spring alone, drops\n"
      << "# the tangential dashpot while sliding, and keeps a pair's history after the spheres part.\n";
  auto matrix = [&](const char* name, auto value) {
    out << "fix " << name << " all property/global " << name << " peratomtypepair " << n;
    for (const contact::LiggghtsEquivalent& e : pairs) out << ' ' << value(e);
    out << '\n';
  };
  matrix("kn", [](const contact::LiggghtsEquivalent& e) { return e.pair.normal[0]; });
  matrix("kt", [](const contact::LiggghtsEquivalent& e) { return e.pair.normal[1]; });
  matrix("gamman", [](const contact::LiggghtsEquivalent& e) { return e.pair.normal[2]; });
  matrix("gammat", [](const contact::LiggghtsEquivalent& e) { return e.pair.normal[3]; });
  matrix("coefficientFriction", [](const contact::LiggghtsEquivalent& e) { return e.pair.tangential[0]; });
  if (rolling)
    matrix("coefficientRollingFriction", [](const contact::LiggghtsEquivalent& e) { return e.pair.rolling[0]; });
  out << "pair_style gran model hooke/stiffness tangential history" << (rolling ? " rolling_friction epsd2" : "")
      << " limitForce on\npair_coeff * *\n";
  return out.str();
}

}  // namespace

std::vector<std::string> csv_columns() {
  std::vector<std::string> c = {"id", "source"};
  c.insert(c.end(), kScalarColumns.begin(), kScalarColumns.end());
  for (const char* q : {"q_peak_Pa", "q_ultimate_Pa"})
    for (const char* s : {"70000", "140000"}) c.push_back(std::string(q) + "_" + s);
  c.push_back("contact_law");
  return c;
}

json export_json(const std::vector<library::SoilUnitRecord>& units) {
  json out = json::array();
  for (const auto& u : units) {
    json r = u.row;
    r["id"] = u.id;
    r["source"] = u.source;
    r["created_at"] = u.created_at;
    out.push_back(r);
  }
  return out;
}

std::string export_units(const std::vector<library::SoilUnitRecord>& units, const std::string& format,
                         const CrosscheckIndex& crosschecks, const FullSizeIndex& full_size) {
  if (format == "csv") return csv(units);
  if (format == "json") return export_json(units).dump(2) + "\n";
  if (format == "markdown") return markdown(units, crosschecks, full_size);
  if (format == "lsdyna") return lsdyna(units);
  if (format == "lammps") return lammps(units);
  return liggghts(units);
}

}  // namespace soilunit
