#include "measured_curves.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/text_format.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;

/// A column of the file: the quantity, and the factor to SI.
struct Column {
  std::string quantity;  ///< confining, axial_strain, q, volumetric_strain
  double to_si = 1;
};

const std::map<std::string, Column> kColumns = {
    {"confining_Pa", {"confining", 1}},           {"confining_kPa", {"confining", 1e3}},
    {"axial_strain", {"axial_strain", 1}},        {"axial_strain_pct", {"axial_strain", 1e-2}},
    {"q_Pa", {"q", 1}},                           {"q_kPa", {"q", 1e3}},
    {"q_MPa", {"q", 1e6}},                        {"volumetric_strain", {"volumetric_strain", 1}},
    {"volumetric_strain_pct", {"volumetric_strain", 1e-2}}};

std::string allowed_columns() {
  std::string out;
  for (const auto& [name, c] : kColumns) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

/// Each curve checked the same whether it came from the CSV or the stored JSON.
void check_curves(std::vector<MeasuredCurve>& curves, const std::vector<double>& confining_Pa, double max_axial_strain,
                  const std::string& file, const std::string& where) {
  for (double sigma3 : confining_Pa) {
    const bool found = std::any_of(curves.begin(), curves.end(),
                                   [&](const MeasuredCurve& c) { return std::abs(c.confining_Pa - sigma3) <= 0.5; });
    if (!found)
      throw InputError(file, where, "no curve at " + brief(sigma3, "%.0f") +
                                        " Pa: the target tests that confinement (lab.triaxial.confining_Pa), so the "
                                        "file needs its curve");
  }
  for (MeasuredCurve& c : curves) {
    const std::string at = where + " (curve at " + brief(c.confining_Pa, "%.0f") + " Pa)";
    const bool tested = std::any_of(confining_Pa.begin(), confining_Pa.end(),
                                    [&](double s) { return std::abs(c.confining_Pa - s) <= 0.5; });
    if (!tested) {
      std::string list;
      for (double s : confining_Pa) list += (list.empty() ? "" : ", ") + brief(s, "%.0f");
      throw InputError(file, at, "the target does not test this confinement; lab.triaxial.confining_Pa: " + list);
    }
    if (c.axial_strain.size() < 3) throw InputError(file, at, "needs at least three points, has " + std::to_string(c.axial_strain.size()));
    for (std::size_t k = 0; k < c.axial_strain.size(); ++k) {
      if (c.axial_strain[k] < 0)
        throw InputError(file, at, "axial strain " + brief(c.axial_strain[k], "%g") +
                                       " is negative; strains run from the start of shearing, compression positive");
      if (k > 0 && !(c.axial_strain[k] > c.axial_strain[k - 1]))
        throw InputError(file, at, "axial strain " + brief(c.axial_strain[k], "%g") + " after " +
                                       brief(c.axial_strain[k - 1], "%g") + " is not increasing (point " +
                                       std::to_string(k + 1) + "); give each curve in order of strain");
    }
    // A thousandth of slack: a test's last recorded point lands a step past its target strain.
    if (c.axial_strain.back() > max_axial_strain * (1 + 1e-3))
      throw InputError(file, at, "reaches axial strain " + brief(c.axial_strain.back(), "%g") +
                                     ", past the test's lab.triaxial.max_axial_strain " + brief(max_axial_strain, "%g") +
                                     " (raise it, or cut the curve)");
    if (!(*std::max_element(c.q_Pa.begin(), c.q_Pa.end()) > 0))
      throw InputError(file, at, "its deviator stress is never positive: no curve to fit");
  }
  std::sort(curves.begin(), curves.end(), [](const auto& a, const auto& b) { return a.confining_Pa < b.confining_Pa; });
}

double interpolate(const std::vector<lab::TriaxialPoint>& c, double strain, double lab::TriaxialPoint::*value) {
  const double origin = c.front().axial_strain;
  if (strain <= 0) return c.front().*value;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double a = c[k - 1].axial_strain - origin, b = c[k].axial_strain - origin;
    if (strain <= b) return c[k - 1].*value + (strain - a) / (b - a) * (c[k].*value - c[k - 1].*value);
  }
  return c.back().*value;
}

}  // namespace

std::vector<MeasuredCurve> read_measured_curves(const std::filesystem::path& path,
                                                const std::vector<double>& confining_Pa, double max_axial_strain) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(file, "", "cannot open the measured curves (CSV)");
  std::string line;
  std::size_t number = 0;
  std::vector<Column> columns;
  while (columns.empty() && std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::map<std::string, std::string> seen;
    for (const std::string& name : split(line)) {
      const auto it = kColumns.find(name);
      if (it == kColumns.end())
        throw InputError(file, "line " + std::to_string(number),
                         "column \"" + name + "\" is not allowed: a column names its quantity and unit; allowed: " +
                             allowed_columns());
      if (seen.count(it->second.quantity))
        throw InputError(file, "line " + std::to_string(number),
                         "columns \"" + seen[it->second.quantity] + "\" and \"" + name + "\" give the same quantity");
      seen[it->second.quantity] = name;
      columns.push_back(it->second);
    }
    for (const char* needed : {"confining", "axial_strain", "q"})
      if (!seen.count(needed))
        throw InputError(file, "line " + std::to_string(number),
                         std::string("the header has no ") + needed + " column; allowed: " + allowed_columns());
  }
  if (columns.empty()) throw InputError(file, "", "empty: expected a header and the curves' points");
  const bool has_volume = std::any_of(columns.begin(), columns.end(), [](const Column& c) { return c.quantity == "volumetric_strain"; });
  std::vector<MeasuredCurve> curves;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    const std::string where = "line " + std::to_string(number);
    if (cells.size() != columns.size())
      throw InputError(file, where, std::to_string(cells.size()) + " values for " + std::to_string(columns.size()) + " columns");
    std::map<std::string, double> v;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(cells[k].c_str(), &end);
      if (cells[k].empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        throw InputError(file, where, "\"" + cells[k] + "\" is not a finite number");
      v[columns[k].quantity] = x * columns[k].to_si;
    }
    if (curves.empty() || std::abs(curves.back().confining_Pa - v["confining"]) > 0.5) {
      for (const MeasuredCurve& c : curves)
        if (std::abs(c.confining_Pa - v["confining"]) <= 0.5)
          throw InputError(file, where, "the curve at " + brief(v["confining"], "%.0f") +
                                            " Pa starts again: give each confinement's points together");
      curves.push_back({v["confining"], {}, {}, {}});
    }
    MeasuredCurve& c = curves.back();
    c.axial_strain.push_back(v["axial_strain"]);
    c.q_Pa.push_back(v["q"]);
    if (has_volume) c.volumetric_strain.push_back(v["volumetric_strain"]);
  }
  check_curves(curves, confining_Pa, max_axial_strain, file, "measured curves");
  return curves;
}

json measured_curves_json(const std::string& file, const std::vector<MeasuredCurve>& curves) {
  json list = json::array();
  for (const MeasuredCurve& c : curves) {
    json one = {{"confining_Pa", c.confining_Pa}, {"axial_strain", c.axial_strain}, {"q_Pa", c.q_Pa}};
    if (!c.volumetric_strain.empty()) one["volumetric_strain"] = c.volumetric_strain;
    list.push_back(one);
  }
  return {{"file", file}, {"curves", list}};
}

std::vector<MeasuredCurve> measured_curves_from_json(const json& value, const std::string& source,
                                                     const std::string& path, const std::vector<double>& confining_Pa,
                                                     double max_axial_strain) {
  if (!value.is_object() || !value.contains("curves") || !value["curves"].is_array())
    throw InputError(source, path, "expected a CSV file name, or {\"file\", \"curves\": [...]}, got " + value.dump());
  std::vector<MeasuredCurve> curves;
  for (std::size_t k = 0; k < value["curves"].size(); ++k) {
    const json& c = value["curves"][k];
    const std::string at = path + "/curves/" + std::to_string(k);
    auto numbers = [&](const char* key, bool required) {
      std::vector<double> out;
      if (!c.contains(key)) {
        if (required) throw InputError(source, at, std::string("missing \"") + key + "\"");
        return out;
      }
      for (const json& x : c[key]) {
        if (!x.is_number()) throw InputError(source, at + "/" + key, x.dump() + " is not a number");
        out.push_back(x.get<double>());
      }
      return out;
    };
    if (!c.is_object() || !c.contains("confining_Pa") || !c["confining_Pa"].is_number())
      throw InputError(source, at, "a curve needs \"confining_Pa\", \"axial_strain\" and \"q_Pa\"");
    MeasuredCurve m{c["confining_Pa"].get<double>(), numbers("axial_strain", true), numbers("q_Pa", true),
                    numbers("volumetric_strain", false)};
    if (m.q_Pa.size() != m.axial_strain.size() ||
        (!m.volumetric_strain.empty() && m.volumetric_strain.size() != m.axial_strain.size()))
      throw InputError(source, at, "its series differ in length");
    curves.push_back(std::move(m));
  }
  check_curves(curves, confining_Pa, max_axial_strain, source, path);
  return curves;
}

double MisfitSum::rms() const { return count ? std::sqrt(squared / double(count)) : std::nan(""); }

MisfitSum curve_misfit(const MeasuredCurve& lab, const std::vector<lab::TriaxialPoint>& simulated) {
  MisfitSum sum;
  if (simulated.size() < 2) return {std::nan(""), 1};
  const double q_scale = *std::max_element(lab.q_Pa.begin(), lab.q_Pa.end());
  double v_scale = 1e-3;
  if (!lab.volumetric_strain.empty()) {
    const auto [lo, hi] = std::minmax_element(lab.volumetric_strain.begin(), lab.volumetric_strain.end());
    v_scale = std::max(v_scale, *hi - *lo);
  }
  for (std::size_t k = 0; k < lab.axial_strain.size(); ++k) {
    const double r_q = (interpolate(simulated, lab.axial_strain[k], &lab::TriaxialPoint::q_Pa) - lab.q_Pa[k]) / q_scale;
    sum.squared += r_q * r_q, ++sum.count;
    if (lab.volumetric_strain.empty()) continue;
    // Volumetric strain from the start of shearing, as the lab's.
    const double sim_v = interpolate(simulated, lab.axial_strain[k], &lab::TriaxialPoint::volumetric_strain) -
                         simulated.front().volumetric_strain;
    const double r_v = (sim_v - lab.volumetric_strain[k]) / v_scale;
    sum.squared += r_v * r_v, ++sum.count;
  }
  return sum;
}

}  // namespace soilunit::calibrator
