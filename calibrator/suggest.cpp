#include "suggest.hpp"
#include "nlopt_objective.hpp"

#include <algorithm>
#include <tuple>
#include <cmath>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <variant>

#include "contact/submodels/registry.hpp"
#include "core/text_format.hpp"
#include "gaussian_process.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;
using Point = std::map<std::string, double>;

struct Sample {
  Point point;  ///< full_parameter_point of the evaluation
  double value = 0;
};

/// The campaigns of one compatibility key and what they sampled.
struct Group {
  std::string key;
  Target target;  ///< the newest campaign's
  json target_json;
  std::vector<std::int64_t> campaign_ids;
  std::vector<Sample> density, strength;  ///< D_rel_pct of packings, phi_peak_deg of triaxial tests
};

std::string dialect_of(const Target& t) { return contact::dialect_name(t.lab.law.dialect); }

/// The evaluation's parameter values by name ("packing.mu_sliding": 0.3, ...).
Point values_of(const library::EvaluationRecord& e) {
  Point v;
  for (const char* stage : {"packing", "test"})
    if (e.params.contains(stage))
      for (const auto& [name, value] : e.params[stage].items())
        if (value.is_number()) v[name] = value.get<double>();
  return v;
}

std::vector<Group> groups_of(library::Library& library, const SuggestRequest& request) {
  std::map<std::string, Group> by_key;
  for (const library::CampaignRecord& c : library.campaigns()) {
    // Finished campaigns only: a suggestion then stays the same until another
    // campaign finishes (a killed `suggest --verify` or warm start, rerun,
    // meets the same suggestion and resumes its own campaign).
    if (c.status != "done" || request.excluded_campaigns.count(c.id)) continue;
    Target t;
    try {
      t = parse_target(c.target.dump(), "campaign " + std::to_string(c.id) + "'s target");
    } catch (const std::exception&) {
      continue;  // a target this build no longer reads samples nothing it can reproduce
    }
    if (request.psd && t.psd != *request.psd) continue;
    if (request.dialect && dialect_of(t) != *request.dialect) continue;
    const std::string key = compatibility_key(t);
    if (request.group_key && key != *request.group_key) continue;
    Group& g = by_key[key];
    g.key = key;
    g.campaign_ids.push_back(c.id);
    g.target_json = c.target;  // campaigns come oldest first: the newest wins
    for (const library::EvaluationRecord& e : library.evaluations(c.id)) {
      if (e.status != "ok") continue;
      const Point point = full_parameter_point(t, values_of(e));
      if (e.results.contains("D_rel_pct") && e.results["D_rel_pct"].is_number())
        g.density.push_back({point, e.results["D_rel_pct"].get<double>()});
      if (e.results.contains("phi_peak_deg") && e.results["phi_peak_deg"].is_number())
        g.strength.push_back({point, e.results["phi_peak_deg"].get<double>()});
    }
    g.target = std::move(t);
  }
  // The fit must depend on what the library holds, not on the order it was
  // stored in: campaigns finished in another order give the same bits.
  const auto by_point = [](const Sample& a, const Sample& b) {
    return std::tie(a.point, a.value) < std::tie(b.point, b.value);
  };
  std::vector<Group> out;
  for (auto& [key, g] : by_key) {
    std::sort(g.density.begin(), g.density.end(), by_point);
    std::sort(g.strength.begin(), g.strength.end(), by_point);
    out.push_back(std::move(g));
  }
  return out;
}

/// A property's model: a Gaussian process over the inputs that vary, or, when
/// none does, the samples' mean and scatter.
class PropertyModel {
 public:
  PropertyModel(const std::vector<Sample>& samples, const std::vector<std::string>& inputs,
                const std::map<std::string, std::pair<double, double>>& box)
      : inputs_(inputs), box_(box) {
    const std::size_t n = samples.size();
    Eigen::VectorXd y(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) y[Eigen::Index(k)] = samples[k].value;
    const double mean = y.mean();
    const double sd = n > 1 ? std::sqrt((y.array() - mean).square().sum() / double(n - 1)) : 0.0;
    if (inputs_.empty() || !(sd > 0)) {
      constant_ = PredictedProperty{mean, sd / std::sqrt(double(n)), sd};
      return;
    }
    Eigen::MatrixXd x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(inputs_.size()));
    for (std::size_t k = 0; k < n; ++k) x.row(Eigen::Index(k)) = scaled(samples[k].point).transpose();
    gp_ = GaussianProcess::fit(x, y);
  }

  PredictedProperty predict(const Point& p) const {
    if (!gp_) return constant_;
    const GaussianPrediction g = gp_->predict(scaled(p));
    return {g.mean, g.sd, gp_->noise_sd()};
  }

 private:
  Eigen::VectorXd scaled(const Point& p) const {
    Eigen::VectorXd u(static_cast<Eigen::Index>(inputs_.size()));
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
      const auto [lo, hi] = box_.at(inputs_[k]);
      u[Eigen::Index(k)] = (p.at(inputs_[k]) - lo) / (hi - lo);
    }
    return u;
  }

  std::vector<std::string> inputs_;
  std::map<std::string, std::pair<double, double>> box_;
  std::optional<GaussianProcess> gp_;
  PredictedProperty constant_;
};

double expected_miss(const PredictedProperty& phi, const PredictedProperty& d, const SuggestRequest& r) {
  const double a = phi.mean - r.phi_peak_deg, b = d.mean - r.d_rel_pct;
  return (a * a + phi.sd * phi.sd) / (r.phi_tolerance_deg * r.phi_tolerance_deg) +
         (b * b + d.sd * d.sd) / (r.d_rel_tolerance_pct * r.d_rel_tolerance_pct);
}

std::pair<double, double> range_of(const std::vector<Sample>& samples) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Sample& s : samples) lo = std::min(lo, s.value), hi = std::max(hi, s.value);
  return {lo, hi};
}

/// Fewest samples a model of d inputs is fitted to: a few per input, so the
/// length scales are estimated rather than guessed.
std::size_t samples_needed(std::size_t inputs) { return std::max<std::size_t>(4, 2 * inputs + 2); }

std::string group_label(const Group& g) {
  std::string ids;
  for (std::int64_t id : g.campaign_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  return g.target.psd + ", " + std::to_string(g.target.lab.specimen.particles) + " spheres, " + dialect_of(g.target) +
         " law (campaign" + (g.campaign_ids.size() > 1 ? "s " : " ") + ids + ")";
}

/// The suggestion from one group, or the reason it has none.
std::variant<Suggestion, std::string> suggest_in(const Group& g, const SuggestRequest& r) {
  // The inputs that vary over the group's samples; the rest are fixed.
  // The sampled box: packing parameters over every sample (a triaxial test's
  // specimen was packed with them), test parameters over the triaxial tests
  // only (a packing's test values are the lab config's, never run).
  std::map<std::string, std::pair<double, double>> box;
  std::map<std::string, std::size_t> seen;
  auto widen = [&](const Sample& s, bool test_too) {
    for (const auto& [name, v] : s.point) {
      if (!test_too && name.rfind("packing.", 0) != 0) continue;
      auto [it, fresh] = box.try_emplace(name, v, v);
      it->second.first = std::min(it->second.first, v), it->second.second = std::max(it->second.second, v);
      ++seen[name];
    }
  };
  for (const Sample& s : g.density) widen(s, false);
  for (const Sample& s : g.strength) widen(s, true);
  std::erase_if(box, [&](const auto& b) {
    const bool packing = b.first.rfind("packing.", 0) == 0;
    return seen[b.first] != g.strength.size() + (packing ? g.density.size() : 0);
  });
  std::vector<std::string> density_inputs, strength_inputs, searched;
  Suggestion out;
  for (const auto& [name, b] : box) {
    const bool varies = b.second - b.first > 1e-12 * std::max(1.0, std::abs(b.second));
    const bool pinned = r.pinned.count(name) > 0;
    if (!varies) {
      out.fixed[name] = pinned ? r.pinned.at(name) : b.first;
      continue;
    }
    if (name.rfind("packing.", 0) == 0) density_inputs.push_back(name);
    strength_inputs.push_back(name);
    if (pinned) out.fixed[name] = r.pinned.at(name);
    else searched.push_back(name);
  }
  // A held value the group never sampled would be extrapolated, or, for an
  // input the group never varied, ignored: no suggestion.
  for (const auto& [name, v] : r.pinned) {
    const auto it = box.find(name);
    if (it == box.end()) continue;
    const auto [lo, hi] = it->second;
    const double slack = 1e-9 * std::max(1.0, std::abs(hi));
    if (v < lo - slack || v > hi + slack)
      return "holds " + name + " at " + brief(v, "%g") + ", which its campaigns sampled only " +
             (hi - lo > slack ? "within " + brief(lo, "%g") + "-" + brief(hi, "%g") : "at " + brief(lo, "%g"));
  }
  if (searched.empty()) return "varied none of the parameters the request leaves free";
  if (g.density.size() < samples_needed(density_inputs.size()))
    return "has " + std::to_string(g.density.size()) + " packings, needs " +
           std::to_string(samples_needed(density_inputs.size()));
  if (g.strength.size() < samples_needed(strength_inputs.size()))
    return "has " + std::to_string(g.strength.size()) + " triaxial evaluations, needs " +
           std::to_string(samples_needed(strength_inputs.size()));
  out.sampled_phi_deg = range_of(g.strength);
  out.sampled_d_rel_pct = range_of(g.density);
  // The request must lie among the responses sampled (half a tolerance of slack):
  // beyond them the surrogate would extrapolate.
  const auto outside = [](double v, std::pair<double, double> range, double tol) {
    return v < range.first - 0.5 * tol || v > range.second + 0.5 * tol;
  };
  if (outside(r.phi_peak_deg, out.sampled_phi_deg, r.phi_tolerance_deg))
    return "sampled phi_peak " + brief(out.sampled_phi_deg.first, "%.1f") + "-" +
           brief(out.sampled_phi_deg.second, "%.1f") + " deg only";
  if (outside(r.d_rel_pct, out.sampled_d_rel_pct, r.d_rel_tolerance_pct))
    return "sampled D_rel " + brief(out.sampled_d_rel_pct.first, "%.1f") + "-" +
           brief(out.sampled_d_rel_pct.second, "%.1f") + "% only";
  const PropertyModel d_model(g.density, density_inputs, box);
  const PropertyModel phi_model(g.strength, strength_inputs, box);

  // Search the sampled box in [0, 1] units.
  const std::size_t m = searched.size();
  auto point_at = [&](const std::vector<double>& u) {
    Point p = out.fixed;
    for (std::size_t k = 0; k < m; ++k) {
      const auto [lo, hi] = box[searched[k]];
      p[searched[k]] = lo + std::clamp(u[k], 0.0, 1.0) * (hi - lo);
    }
    return p;
  };
  auto miss_at = [&](const std::vector<double>& u) {
    const Point p = point_at(u);
    return expected_miss(phi_model.predict(p), d_model.predict(p), r);
  };
  std::vector<double> best_u(m, 0.5);
  double best = miss_at(best_u);
  if (m > 0) {
    // Starts: the box's centre and the sampled points the model rates best.
    std::vector<std::pair<double, std::vector<double>>> starts;
    starts.push_back({best, best_u});
    for (const Sample& s : g.strength) {
      std::vector<double> u(m);
      for (std::size_t k = 0; k < m; ++k) {
        const auto [lo, hi] = box[searched[k]];
        u[k] = (s.point.at(searched[k]) - lo) / (hi - lo);
      }
      starts.push_back({miss_at(u), u});
    }
    std::stable_sort(starts.begin(), starts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    starts.erase(std::unique(starts.begin(), starts.end(), [](const auto& a, const auto& b) { return a.second == b.second; }),
                 starts.end());
    Objective f = miss_at;
    for (std::size_t k = 0; k < std::min<std::size_t>(6, starts.size()); ++k) {
      std::vector<double> u = starts[k].second;
      nlopt::opt opt(m == 1 ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, unsigned(m));
      opt.set_lower_bounds(std::vector<double>(m, 0.0));
      opt.set_upper_bounds(std::vector<double>(m, 1.0));
      opt.set_maxeval(300);
      opt.set_xtol_abs(1e-5);
      set_min_objective(opt, f);
      double value = starts[k].first;
      try {
        opt.optimize(u, value);
      } catch (const nlopt::roundoff_limited&) {
        value = miss_at(u);
      }
      if (value < best) best = value, best_u = u;
    }
  }
  const Point at = point_at(best_u);
  for (const std::string& name : searched) out.parameters[name] = at.at(name);
  out.phi_peak_deg = phi_model.predict(at);
  out.d_rel_pct = d_model.predict(at);
  out.expected_miss = best;
  // The confidence box: along each axis from the suggestion, as far as E stays within 1 of its minimum.
  for (std::size_t k = 0; k < m; ++k) {
    const auto [lo, hi] = box[searched[k]];
    out.sampled_box[searched[k]] = {lo, hi};
    double reach[2];
    for (int side = 0; side < 2; ++side) {
      std::vector<double> u = best_u;
      const double step = side ? 0.01 : -0.01;
      while (u[k] + step >= -1e-12 && u[k] + step <= 1 + 1e-12) {
        u[k] += step;
        if (miss_at(u) > best + 1) {
          u[k] -= step;
          break;
        }
      }
      reach[side] = std::clamp(u[k], 0.0, 1.0);
    }
    out.confidence_box[searched[k]] = {lo + reach[0] * (hi - lo), lo + reach[1] * (hi - lo)};
  }
  out.group_key = g.key;
  out.campaign_ids = g.campaign_ids;
  out.density_samples = g.density.size(), out.strength_samples = g.strength.size();
  out.psd = g.target.psd, out.dialect = dialect_of(g.target);
  out.particles = g.target.lab.specimen.particles;
  out.template_target = g.target_json;
  return out;
}

std::string request_text(const SuggestRequest& r) {
  return "phi_peak " + brief(r.phi_peak_deg, "%g") + " +- " + brief(r.phi_tolerance_deg, "%g") + " deg, D_rel " +
         brief(r.d_rel_pct, "%g") + " +- " + brief(r.d_rel_tolerance_pct, "%g") + "%" +
         (r.psd ? ", psd " + *r.psd : std::string()) + (r.dialect ? ", dialect " + *r.dialect : std::string());
}

}  // namespace

std::vector<RankedUnit> rank_units_near(library::Library& library, double phi_peak_deg, double d_rel_pct,
                                        double phi_tolerance_deg, double d_rel_tolerance_pct,
                                        const library::SoilUnitFilter& filter) {
  std::vector<RankedUnit> out;
  for (library::SoilUnitRecord& u : library.soil_units(filter)) {
    const json& phi = u.row.contains("phi_peak_deg") ? u.row["phi_peak_deg"] : json(nullptr);
    const json& d = u.row.contains("relative_density_pct") ? u.row["relative_density_pct"] : json(nullptr);
    if (!phi.is_number() || !d.is_number()) continue;
    const double a = (phi.get<double>() - phi_peak_deg) / phi_tolerance_deg;
    const double b = (d.get<double>() - d_rel_pct) / d_rel_tolerance_pct;
    out.push_back({std::move(u), std::sqrt(a * a + b * b)});
  }
  // Ties keep the library's order (by id): the ranking is reproducible.
  std::stable_sort(out.begin(), out.end(), [](const RankedUnit& a, const RankedUnit& b) { return a.distance < b.distance; });
  return out;
}

Suggestion suggest(library::Library& library, const SuggestRequest& request) {
  library::SoilUnitFilter filter;
  filter.psd = request.psd;
  auto nearest = [&] {
    std::vector<RankedUnit> n = rank_units_near(library, request.phi_peak_deg, request.d_rel_pct,
                                                request.phi_tolerance_deg, request.d_rel_tolerance_pct, filter);
    if (n.size() > 3) n.resize(3);
    return n;
  };
  const std::vector<Group> groups = groups_of(library, request);
  if (groups.empty())
    throw CannotSuggest("the library " + library.path() + " holds no campaign for " + request_text(request) +
                            "; run a calibration campaign first (soilunit calibrate)",
                        nearest());
  std::optional<Suggestion> best;
  std::string reasons;
  for (const Group& g : groups) {
    auto s = suggest_in(g, request);
    if (auto* why = std::get_if<std::string>(&s)) {
      reasons += "\n  " + group_label(g) + ": " + *why;
      continue;
    }
    Suggestion& candidate = std::get<Suggestion>(s);
    if (!best || candidate.expected_miss < best->expected_miss) best = std::move(candidate);
  }
  if (!best)
    throw CannotSuggest("the request (" + request_text(request) + ") lies outside what the library " + library.path() +
                            " has sampled:" + reasons,
                        nearest());
  // The surrogate must promise the request: its predicted mean within the
  // tolerance, and its own uncertainty below it.
  const bool phi_ok = std::abs(best->phi_peak_deg.mean - request.phi_peak_deg) <= request.phi_tolerance_deg &&
                      best->phi_peak_deg.sd <= request.phi_tolerance_deg;
  const bool d_ok = std::abs(best->d_rel_pct.mean - request.d_rel_pct) <= request.d_rel_tolerance_pct &&
                    best->d_rel_pct.sd <= request.d_rel_tolerance_pct;
  if (!phi_ok || !d_ok)
    throw CannotSuggest("the library's surrogate cannot promise the request (" + request_text(request) +
                            "): its best point predicts " + prediction_summary(*best) +
                            "; calibrate this state with a campaign (its evaluations then sample this region)",
                        nearest());
  return *best;
}

json target_from_suggestion(const Suggestion& s, const SuggestRequest& request,
                            const std::map<std::string, std::pair<double, double>>& bounds,
                            const std::vector<std::uint64_t>& verification_seeds, const std::string& name) {
  json t = s.template_target;
  t["name"] = name;
  t["density_state"] = name;
  t["description"] = "soilunit suggest: " + request_text(request) + ", from the library's campaigns";
  json free = json::array();
  for (const auto& [parameter, value] : s.parameters) {
    const auto [lo, hi] = bounds.at(parameter);
    free.push_back({{"name", parameter}, {"bounds", {lo, std::max(hi, lo + 1e-9)}}, {"start", value}});
  }
  t["free"] = free;
  t["goals"] = {{"phi_peak_deg", {{"value", request.phi_peak_deg}, {"tolerance", request.phi_tolerance_deg}}},
                {"D_rel_pct", {{"value", request.d_rel_pct}, {"tolerance", request.d_rel_tolerance_pct}}}};
  if (!verification_seeds.empty()) t["seeds"]["verification"] = verification_seeds;
  t.erase("crosscheck");
  t.erase("start");
  t.erase("measured_curves");  // the goals are the request's
  t.erase("full_size_check");
  return t;
}

std::string prediction_summary(const Suggestion& s) {
  return "phi_peak " + brief(s.phi_peak_deg.mean, "%.2f") + " +- " + brief(s.phi_peak_deg.sd, "%.2f") +
         " deg (one specimen scatters " + brief(s.phi_peak_deg.seed_sd, "%.2f") + "), D_rel " +
         brief(s.d_rel_pct.mean, "%.1f") + " +- " + brief(s.d_rel_pct.sd, "%.1f") + "% (one specimen scatters " +
         brief(s.d_rel_pct.seed_sd, "%.1f") + ")";
}

json suggestion_json(const Suggestion& s) {
  auto property = [](const PredictedProperty& p) { return json{{"mean", p.mean}, {"sd", p.sd}, {"seed_sd", p.seed_sd}}; };
  auto boxes = [](const std::map<std::string, std::pair<double, double>>& b) {
    json out = json::object();
    for (const auto& [name, range] : b) out[name] = {range.first, range.second};
    return out;
  };
  return {{"campaign_ids", s.campaign_ids},
          {"psd", s.psd},
          {"dialect", s.dialect},
          {"particles", s.particles},
          {"density_samples", s.density_samples},
          {"strength_samples", s.strength_samples},
          {"parameters", s.parameters},
          {"fixed", s.fixed},
          {"sampled_box", boxes(s.sampled_box)},
          {"confidence_box", boxes(s.confidence_box)},
          {"predicted", {{"phi_peak_deg", property(s.phi_peak_deg)}, {"D_rel_pct", property(s.d_rel_pct)}}},
          {"expected_miss", s.expected_miss},
          {"sampled_phi_peak_deg", {s.sampled_phi_deg.first, s.sampled_phi_deg.second}},
          {"sampled_D_rel_pct", {s.sampled_d_rel_pct.first, s.sampled_d_rel_pct.second}}};
}

}  // namespace soilunit::calibrator
