#include "decks/engine_curve.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace soilunit::decks {

EngineTriaxialCurve read_engine_triaxial_curve(const std::filesystem::path& file, double solid_volume_m3,
                                               double rate_1_s, const lab::GrainScale& grains) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  EngineTriaxialCurve out;
  std::string line;
  double h0 = 0, v0 = 0;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.rfind("# consolidation_steps ", 0) == 0) {
      char* end = nullptr;
      const unsigned long long steps = std::strtoull(line.c_str() + 22, &end, 10);
      if (end == line.c_str() + 22 || (*end != '\0' && *end != '\r'))
        throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": expected a step count, got \"" +
                                 line + "\"");
      out.consolidation_steps = steps;
    }
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    // strtod, not >>: a diverged run prints nan and inf, which >> does not read.
    std::istringstream row(line);
    std::vector<double> v;
    bool numbers = true;
    for (std::string token; row >> token;) {
      char* end = nullptr;
      v.push_back(std::strtod(token.c_str(), &end));
      numbers = numbers && end && *end == '\0';
    }
    const double step = v.size() > 0 ? v[0] : 0;
    const double l[3] = {v.size() > 3 ? v[1] : 0, v.size() > 3 ? v[2] : 0, v.size() > 3 ? v[3] : 0};
    const double s[3] = {v.size() > 6 ? v[4] : 0, v.size() > 6 ? v[5] : 0, v.size() > 6 ? v[6] : 0};
    if (!numbers || v.size() != 7)
      throw std::runtime_error(file.string() + ":" + std::to_string(number) +
                               ": expected 7 numbers (step lx ly lz sxx syy szz), got \"" + line + "\"");
    if (!(step >= 0) || !std::isfinite(step) || step != std::floor(step))
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": the step " + std::to_string(step) +
                               " is not a whole number >= 0");
    // One row per step: LAMMPS's fix print also writes at its setup, after
    // the consolidated row the deck printed itself; the first one counts.
    if (!out.run.curve.empty() && std::uint64_t(step) == out.run.steps) continue;
    for (double x : {l[0], l[1], l[2], s[0], s[1], s[2]})
      if (!std::isfinite(x))
        throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": a value is not finite: \"" +
                                 line + "\" (the run diverged)");
    const double volume = l[0] * l[1] * l[2];
    if (out.run.curve.empty()) h0 = l[2], v0 = volume;
    lab::TriaxialPoint p;
    p.axial_strain = 1 - l[2] / h0;
    p.volumetric_strain = 1 - volume / v0;
    p.sigma_axial_Pa = s[2];
    p.sigma_lateral_Pa = 0.5 * (s[0] + s[1]);
    p.q_Pa = p.sigma_axial_Pa - p.sigma_lateral_Pa;
    p.p_Pa = (s[0] + s[1] + s[2]) / 3;
    p.void_ratio = volume / solid_volume_m3 - 1;
    p.inertial_number =
        p.p_Pa > 0 ? rate_1_s * grains.mean_diameter_m * std::sqrt(grains.mean_density_kg_m3 / p.p_Pa) : 0.0;
    out.run.curve.push_back(p);
    out.run.steps = std::uint64_t(step);
  }
  if (out.run.curve.size() < 2)
    throw std::runtime_error(file.string() + ": " + std::to_string(out.run.curve.size()) +
                             " curve rows; a triaxial run writes its consolidated state and at least one more");
  out.void_ratio0 = out.run.curve.front().void_ratio;
  out.run.axial_strain_rate_1_s = rate_1_s;
  return out;
}

}  // namespace soilunit::decks
