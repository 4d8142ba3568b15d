#include "evaluation_farm.hpp"

#include <omp.h>

#include <chrono>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "evaluation_results.hpp"
#include "lab/lab_program.hpp"
#include "library.hpp"

namespace soilunit::calibrator {

using nlohmann::json;

json to_json(const EvaluationJob& job) {
  return {{"target", job.target_text}, {"triaxial", job.triaxial}, {"packing", job.packing},
          {"test", job.test},          {"seed", job.seed},         {"curves", job.curves}};
}

EvaluationJob job_from_json(const json& j) {
  EvaluationJob job;
  job.target_text = j.at("target").get<std::string>();
  job.triaxial = j.at("triaxial").get<bool>();
  job.packing = j.at("packing").get<ParameterValues>();
  job.test = j.at("test").get<ParameterValues>();
  job.seed = j.at("seed").get<std::uint64_t>();
  job.curves = j.at("curves").get<bool>();
  return job;
}

json to_json(const EvaluationOutcome& o) {
  return {{"results", o.results}, {"status", o.status}, {"particles", o.particles}, {"steps", o.steps},
          {"wall_s", o.wall_s},   {"threads", o.threads}, {"curves", o.curves}};
}

EvaluationOutcome outcome_from_json(const json& j) {
  EvaluationOutcome o;
  o.results = j.at("results");
  o.status = j.at("status").get<std::string>();
  o.particles = j.at("particles").get<std::int64_t>();
  o.steps = j.at("steps").get<std::int64_t>();
  o.wall_s = j.at("wall_s").get<double>();
  o.threads = j.at("threads").get<std::int64_t>();
  o.curves = j.at("curves");
  return o;
}

namespace {

/// A triaxial programme's curves as the library stores them, one per confinement.
json curves_json(const std::vector<lab::TriaxialTest>& tests) {
  json out = json::array();
  for (const lab::TriaxialTest& t : tests) {
    json series = {{"axial_strain", json::array()}, {"q_Pa", json::array()}, {"p_Pa", json::array()},
                   {"volumetric_strain", json::array()}, {"void_ratio", json::array()}};
    for (const lab::TriaxialPoint& p : t.run.curve) {
      series["axial_strain"].push_back(p.axial_strain);
      series["q_Pa"].push_back(p.q_Pa);
      series["p_Pa"].push_back(p.p_Pa);
      series["volumetric_strain"].push_back(p.volumetric_strain);
      series["void_ratio"].push_back(p.void_ratio);
    }
    out.push_back({{"confining_Pa", t.confining_Pa}, {"series", series}});
  }
  return out;
}

}  // namespace

const Target& JobRunner::target_of(const std::string& text) {
  auto it = targets_.find(text);
  if (it == targets_.end())
    it = targets_.emplace(text, std::make_unique<Target>(parse_target(text, "the campaign's stored target"))).first;
  return *it->second;
}

const lab::Specimen& JobRunner::specimen_of(const Target& target, const ParameterValues& packing, std::uint64_t seed) {
  const std::string key = library::hash_text(target.canonical_text) + json(packing).dump() + "#" + std::to_string(seed);
  auto it = specimens_.find(key);
  if (it == specimens_.end()) {
    lab::LabConfig lab = apply_parameters(target, packing);
    lab.specimen.seed = seed;
    it = specimens_.emplace(key, lab::pack_specimen(lab).specimen).first;
  }
  return it->second;
}

EvaluationOutcome JobRunner::run(const EvaluationJob& job) {
  const Target& target = target_of(job.target_text);
  EvaluationOutcome out;
  out.threads = omp_get_max_threads();
  const auto start = std::chrono::steady_clock::now();
  try {
    if (!job.triaxial) {
      lab::LabConfig lab = apply_parameters(target, job.packing);
      lab.specimen.seed = job.seed;
      const lab::PackResult r = lab::pack_specimen(lab);
      out.particles = std::int64_t(r.specimen.state.particles.size());
      out.steps = std::int64_t(r.compression.steps);
      out.results = pack_results(r);
    } else {
      ParameterValues all = job.packing;
      all.insert(job.test.begin(), job.test.end());
      const lab::LabConfig lab = apply_parameters(target, all);
      const lab::Specimen& specimen = specimen_of(target, job.packing, job.seed);
      StrengthOutcome s = strength_results(lab, specimen, target.measured_curves);
      out.particles = std::int64_t(specimen.state.particles.size());
      out.steps = std::int64_t(s.steps);
      out.results = std::move(s.results);
      if (job.curves) out.curves = curves_json(s.tests);
    }
  } catch (const SimulationError& e) {
    out.results = {{"error", e.what()}};
    out.status = "unstable";
  }
  out.wall_s = seconds_since(start);
  return out;
}

void LocalFarm::run(const std::vector<EvaluationJob>& jobs, const OutcomeSink& sink) {
  for (std::size_t k = 0; k < jobs.size(); ++k) sink(k, runner_.run(jobs[k]));
}

}  // namespace soilunit::calibrator
