#include "export/library_export.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "contact/relations.hpp"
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
    out << '\n';
  }
  return out.str();
}

std::string markdown(const std::vector<library::SoilUnitRecord>& units) {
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
      {"PSD", [](const json& r) { return r.value("psd", "-"); }},
      {"R1 / R2 [mm]", [](const json& r) {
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
  const std::vector<Line> strength = {
      {"peak shear strength q at 70 kPa [kPa]", q("q_peak_Pa", "70000")},
      {"peak shear strength q at 140 kPa [kPa]", q("q_peak_Pa", "140000")},
      {"ultimate shear strength q at 70 kPa [kPa]", q("q_ultimate_Pa", "70000")},
      {"ultimate shear strength q at 140 kPa [kPa]", q("q_ultimate_Pa", "140000")},
      {"peak friction angle [deg]", scalar("phi_peak_deg", "%.1f")},
      {"secant friction angle [deg]", scalar("phi_secant_deg", "%.1f")},
      {"constant-volume friction angle [deg]", scalar("phi_cv_deg", "%.1f")},
  };
  lines.insert(lines.end(), strength.begin(), strength.end());
  for (const Line& l : lines) {
    out << "| " << l.label << " |";
    for (const auto& u : units) out << " " << l.value(u.row) << " |";
    out << '\n';
  }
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

std::string lammps(const std::vector<library::SoilUnitRecord>& units) {
  std::ostringstream out;
  char b[512];
  for (const auto& u : units) {
    const json& r = u.row;
    const std::vector<SphereType> types = sphere_types(r);
    out << "# soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << "\n"
        << "# pair_style granular, per type pair: hooke k_n eta_n, tangential linear_history k_t x_gamma_t mu,\n"
        << "# rolling sds k_roll gamma_roll mu_roll. k_n from Eqn 2.4.1.1 (NormK K_i R_i K_j R_j / (K_i R_i + K_j R_j)),\n"
        << "# eta_n = 2 NDAMP sqrt(m_eff k_n) for spheres of the type's radius; mu = sliding + jamming (mean over\n"
        << "# the two types for unlike pairs; soilunit mixes geometrically). Not mapped: LAMMPS's sds rolling\n"
        << "# spring differs from the report's elastic limit mu_r F_N / k_T; NormK < 0 (absolute k_N).\n"
        << "pair_style granular\n";
    const double normk = r.value("normk", 1.0), sheark = r.value("sheark", 2.0 / 7), ndamp = r.value("ndamp", 0.0),
                 tdamp = r.value("tdamp", 0.0);
    for (std::size_t a = 0; a < types.size(); ++a)
      for (std::size_t c = a; c < types.size(); ++c) {
        const SphereType& i = types[a];
        const SphereType& j = types[c];
        const double kri = i.young / (3 * (1 - 2 * i.poisson)) * i.radius_m;
        const double krj = j.young / (3 * (1 - 2 * j.poisson)) * j.radius_m;
        const double k_n = normk * kri * krj / (kri + krj);
        const double mi = i.density * 4.0 / 3 * kPi * std::pow(i.radius_m, 3);
        const double mj = j.density * 4.0 / 3 * kPi * std::pow(j.radius_m, 3);
        const double m_eff = mi * mj / (mi + mj);
        const double eta_n = 2 * ndamp * std::sqrt(m_eff * k_n);
        const double x_gamma_t = ndamp > 0 ? tdamp * std::sqrt(sheark) / ndamp : 0.0;  // eta_t = x eta_n
        const double mu = std::sqrt((i.mu_s + i.mu_j) * (j.mu_s + j.mu_j));
        const double mu_r = std::sqrt(i.mu_r * j.mu_r);
        std::snprintf(b, sizeof b,
                      "pair_coeff %zu %zu hooke %.6g %.6g tangential linear_history %.6g %.6g %.6g rolling sds %.6g "
                      "%.6g %.6g damping velocity\n",
                      a + 1, c + 1, k_n, eta_n, sheark * k_n, x_gamma_t, mu, sheark * k_n, 0.0, mu_r);
        out << b;
      }
  }
  return out.str();
}

std::string liggghts(const std::vector<library::SoilUnitRecord>& units) {
  std::ostringstream out;
  for (const auto& u : units) {
    const json& r = u.row;
    const std::vector<SphereType> types = sphere_types(r);
    const double ndamp = r.value("ndamp", 0.0);
    const double e_n = contact::restitution_from_ndamp(ndamp);
    out << "# soilunit soil unit " << u.id << " (" << u.source << "): " << r.value("density_state", "?") << "\n"
        << "# LIGGGHTS 'hooke' derives k_n from E, nu and a characteristic velocity, not from Eqn 2.4.1.1: the\n"
        << "# stiffness does not map exactly (use 'hooke/stiffness' with kn below for an exact k_n). Restitution\n"
        << "# from NDAMP by Eqn 2.4.5.2; TDAMP and ShearK have no separate LIGGGHTS field (k_t = 2/7 k_n there).\n"
        << "# mu = sliding + jamming; rolling friction epsd2.\n"
        << "pair_style gran model hooke tangential history rolling_friction epsd2\n"
        << "fix m1 all property/global youngsModulus peratomtype";
    for (const SphereType& t : types) out << ' ' << t.young;
    out << "\nfix m2 all property/global poissonsRatio peratomtype";
    for (const SphereType& t : types) out << ' ' << t.poisson;
    auto matrix = [&](const char* name, const std::function<double(const SphereType&, const SphereType&)>& f) {
      out << "\nfix " << name << " all property/global " << name << " peratomtypepair " << types.size();
      for (const SphereType& a : types)
        for (const SphereType& b : types) out << ' ' << f(a, b);
    };
    matrix("coefficientRestitution", [&](const SphereType&, const SphereType&) { return e_n; });
    matrix("coefficientFriction",
           [](const SphereType& a, const SphereType& b) { return std::sqrt((a.mu_s + a.mu_j) * (b.mu_s + b.mu_j)); });
    matrix("coefficientRollingFriction", [](const SphereType& a, const SphereType& b) { return std::sqrt(a.mu_r * b.mu_r); });
    out << "\n# for hooke/stiffness: kn of type 1 pair = ";
    if (!types.empty()) {
      const double kr = types[0].young / (3 * (1 - 2 * types[0].poisson)) * types[0].radius_m;
      out << r.value("normk", 1.0) * kr / 2 << " N/m";
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace

std::vector<std::string> csv_columns() {
  std::vector<std::string> c = {"id", "source"};
  c.insert(c.end(), kScalarColumns.begin(), kScalarColumns.end());
  for (const char* q : {"q_peak_Pa", "q_ultimate_Pa"})
    for (const char* s : {"70000", "140000"}) c.push_back(std::string(q) + "_" + s);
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

std::string export_units(const std::vector<library::SoilUnitRecord>& units, const std::string& format) {
  if (format == "csv") return csv(units);
  if (format == "json") return export_json(units).dump(2) + "\n";
  if (format == "markdown") return markdown(units);
  if (format == "lsdyna") return lsdyna(units);
  if (format == "lammps") return lammps(units);
  return liggghts(units);
}

}  // namespace soilunit
