#include "lab/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "lab/lab_program.hpp"

namespace soilunit::lab {
namespace {

template <class T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

double sample_std(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

StudySetting packing_key(StudySetting s) {
  s.inertial_number = 0;  // the rate acts on the shearing stage only
  s.local_damping = 0;    // so does the damping knob (consolidation + shearing)
  return s;
}

double parse_value(const std::string& knob, const std::string& token) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != token.size() || token.empty())
    throw InputError("--sweep", knob, "\"" + token + "\" is not a number");
  return v;
}

void check_range(const std::string& knob, const std::string& token, double v, double lo, double hi, bool lo_open,
                 const char* allowed) {
  if (!std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo))
    throw InputError("--sweep", knob, token + " is out of range; allowed: " + allowed);
}

}  // namespace

StudySweep parse_sweep(const std::vector<std::string>& texts) {
  StudySweep sweep;
  for (const std::string& text : texts) {
    std::string knob;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find(',', start), text.size());
      std::string token = text.substr(start, end - start);
      start = end + 1;
      if (const std::size_t eq = token.find('='); eq != std::string::npos) {
        knob = token.substr(0, eq);
        token = token.substr(eq + 1);
        if (knob != "particles" && knob != "rate" && knob != "dt_factor" && knob != "damping")
          throw InputError("--sweep", knob,
                           "unknown knob \"" + knob + "\"; allowed: particles, rate, dt_factor, damping");
      } else if (knob.empty()) {
        throw InputError("--sweep", "", "\"" + text + "\" must start with a knob name (particles=..., rate=..., "
                                        "dt_factor=..., damping=...)");
      }
      const double v = parse_value(knob, token);
      if (knob == "particles") {
        check_range(knob, token, v, 10, 1e7, false, "whole numbers from 10 to 1e7");
        if (v != std::floor(v)) throw InputError("--sweep", knob, token + " is not a whole number");
        sweep.particles.push_back(std::uint64_t(v));
      } else if (knob == "rate") {
        check_range(knob, token, v, 0, 0.1, true, "inertial numbers in (0, 0.1]");
        sweep.inertial_number.push_back(v);
      } else if (knob == "dt_factor") {
        check_range(knob, token, v, 0, 1, true, "time-step factors in (0, 1]");
        sweep.time_step_factor.push_back(v);
      } else {
        check_range(knob, token, v, 0, 0.99, false, "local damping in [0, 0.99]");
        sweep.local_damping.push_back(v);
      }
    }
  }
  return sweep;
}

StudySweep complete_sweep(StudySweep sweep, const LabConfig& config) {
  if (sweep.particles.empty()) sweep.particles = {config.specimen.particles};
  if (sweep.inertial_number.empty()) sweep.inertial_number = {config.triaxial.inertial_number};
  if (sweep.time_step_factor.empty()) sweep.time_step_factor = {config.time_step_factor};
  if (sweep.local_damping.empty()) sweep.local_damping = {config.test.local_damping};
  sort_unique(sweep.particles);
  sort_unique(sweep.inertial_number);
  sort_unique(sweep.time_step_factor);
  sort_unique(sweep.local_damping);
  return sweep;
}

StudySetting finest_setting(const StudySweep& sweep) {
  return {*std::max_element(sweep.particles.begin(), sweep.particles.end()),
          *std::min_element(sweep.inertial_number.begin(), sweep.inertial_number.end()),
          *std::min_element(sweep.time_step_factor.begin(), sweep.time_step_factor.end()),
          *std::min_element(sweep.local_damping.begin(), sweep.local_damping.end())};
}

std::vector<StudySetting> study_settings(const StudySweep& sweep, StudyDesign design) {
  const StudySetting finest = finest_setting(sweep);
  std::vector<StudySetting> out = {finest};
  auto add = [&](const StudySetting& s) {
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  if (design == StudyDesign::kFull) {
    for (std::uint64_t n : sweep.particles)
      for (double i : sweep.inertial_number)
        for (double f : sweep.time_step_factor)
          for (double d : sweep.local_damping) add({n, i, f, d});
    return out;
  }
  for (std::uint64_t n : sweep.particles) add({n, finest.inertial_number, finest.time_step_factor, finest.local_damping});
  for (double i : sweep.inertial_number) add({finest.particles, i, finest.time_step_factor, finest.local_damping});
  for (double f : sweep.time_step_factor) add({finest.particles, finest.inertial_number, f, finest.local_damping});
  for (double d : sweep.local_damping) add({finest.particles, finest.inertial_number, finest.time_step_factor, d});
  return out;
}

LabConfig config_at(const LabConfig& config, const StudySetting& setting, std::uint64_t seed) {
  LabConfig c = config;
  c.specimen.particles = setting.particles;
  c.specimen.seed = seed;
  c.triaxial.inertial_number = setting.inertial_number;
  c.triaxial.axial_strain_rate_1_s = 0;  // the rate is the inertial number's
  c.time_step_factor = setting.time_step_factor;
  c.test.local_damping = setting.local_damping;  // the packing keeps the config's own
  return c;
}

StudyRun run_study_point(const LabConfig& config, const StudySetting& setting, std::uint64_t seed, PackCache* cache) {
  StudyRun run;
  run.setting = setting;
  run.seed = seed;
  const LabConfig c = config_at(config, setting, seed);
  try {
    const PackCache::Entry* packed = nullptr;
    PackCache::Entry fresh;
    if (cache)
      for (const PackCache::Entry& e : cache->entries)
        if (e.key == packing_key(setting) && e.seed == seed) packed = &e;
    if (!packed) {
      PackResult r = pack_specimen(c);
      fresh = {packing_key(setting), seed, std::move(r.specimen), r.void_ratio, r.wall_s, r.compression.steps};
      if (cache) {
        cache->entries.push_back(std::move(fresh));
        packed = &cache->entries.back();
      } else {
        packed = &fresh;
      }
    }
    run.e0 = packed->void_ratio;
    run.pack_wall_s = packed->wall_s;  // charged even when reused: the cost of a fresh evaluation
    run.steps = packed->steps;
    const auto start = std::chrono::steady_clock::now();
    std::vector<TestProperties> tests;
    for (double sigma3 : c.confining_Pa) {
      const TriaxialTest t = run_triaxial(c, packed->specimen, sigma3);
      tests.push_back(t.properties);
      run.q_peak_Pa.push_back(t.properties.q_peak_Pa);
      run.max_inertial_number = std::max(run.max_inertial_number, t.properties.max_inertial_number);
      run.steps += t.consolidation.steps + t.run.steps;
    }
    run.test_wall_s = seconds_since(start);
    const CombinedProperties combined = combine(tests);
    run.phi_peak_deg = combined.phi_peak_deg;
    run.phi_cv_deg = combined.phi_cv_deg;
  } catch (const SimulationError& e) {
    run.stable = false;
    run.error = e.what();
  }
  return run;
}

StudySummary summarise_study(const std::vector<StudySetting>& settings, const std::vector<StudyRun>& runs) {
  StudySummary out;
  if (settings.empty()) return out;
  struct Group {
    std::vector<double> phi_peak, phi_cv, e0, wall, imax;
    std::vector<std::vector<double>> q_peak;  // per seed, per confinement
    int unstable = 0;
  };
  std::vector<Group> groups(settings.size());
  for (const StudyRun& r : runs) {
    const auto it = std::find(settings.begin(), settings.end(), r.setting);
    if (it == settings.end()) continue;
    Group& g = groups[std::size_t(it - settings.begin())];
    if (!r.stable) {
      ++g.unstable;
      continue;
    }
    g.phi_peak.push_back(r.phi_peak_deg);
    g.phi_cv.push_back(r.phi_cv_deg);
    g.e0.push_back(r.e0);
    g.wall.push_back(r.pack_wall_s + r.test_wall_s);
    g.imax.push_back(r.max_inertial_number);
    g.q_peak.push_back(r.q_peak_Pa);
  }
  auto q_means = [](const Group& g) {
    std::vector<double> m;
    for (const std::vector<double>& q : g.q_peak) {
      if (m.size() < q.size()) m.resize(q.size(), 0.0);
      for (std::size_t k = 0; k < q.size(); ++k) m[k] += q[k] / double(g.q_peak.size());
    }
    return m;
  };
  const Group& ref = groups[0];
  const std::vector<double> ref_q = q_means(ref);
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const Group& g = groups[i];
    StudyRow row;
    row.setting = settings[i];
    row.seeds = int(g.phi_peak.size());
    row.unstable = g.unstable;
    row.phi_peak_deg = mean(g.phi_peak);
    row.phi_cv_deg = mean(g.phi_cv);
    row.e0 = mean(g.e0);
    row.wall_s = mean(g.wall);
    row.max_inertial_number = g.imax.empty() ? 0 : *std::max_element(g.imax.begin(), g.imax.end());
    const std::vector<double> q = q_means(g);
    row.q_peak_Pa = mean(q);
    row.error_phi_peak_deg = std::abs(row.phi_peak_deg - mean(ref.phi_peak));
    row.error_phi_cv_deg = std::abs(row.phi_cv_deg - mean(ref.phi_cv));
    row.error_e0 = std::abs(row.e0 - mean(ref.e0));
    std::vector<double> rel;
    for (std::size_t k = 0; k < std::min(q.size(), ref_q.size()); ++k)
      if (ref_q[k] > 0) rel.push_back(100 * std::abs(q[k] / ref_q[k] - 1));
    row.error_q_peak_pct = mean(rel);
    out.rows.push_back(row);
  }
  out.noise.seeds = int(ref.phi_peak.size());
  out.noise.phi_peak_deg = sample_std(ref.phi_peak);
  out.noise.phi_cv_deg = sample_std(ref.phi_cv);
  out.noise.e0 = sample_std(ref.e0);
  std::vector<double> q_std;
  for (std::size_t k = 0; k < ref_q.size(); ++k) {
    std::vector<double> qk;
    for (const std::vector<double>& q : ref.q_peak)
      if (k < q.size()) qk.push_back(q[k]);
    if (ref_q[k] > 0) q_std.push_back(100 * sample_std(qk) / ref_q[k]);
  }
  out.noise.q_peak_pct = mean(q_std);
  return out;
}

}  // namespace soilunit::lab
