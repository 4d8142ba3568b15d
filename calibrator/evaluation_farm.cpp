#include "evaluation_farm.hpp"

#include <omp.h>

#include <chrono>
#include <stdexcept>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "evaluation_results.hpp"
#include "lab/lab_program.hpp"
#include "library.hpp"

namespace soilunit::calibrator {

using nlohmann::json;

namespace {

const char* kind_name(JobKind kind) {
  switch (kind) {
    case JobKind::kPacking: return "packing";
    case JobKind::kTriaxial: return "triaxial";
    case JobKind::kFullSize: return "full-size";
  }
  return "?";
}

JobKind kind_of(const std::string& name) {
  for (JobKind k : {JobKind::kPacking, JobKind::kTriaxial, JobKind::kFullSize})
    if (name == kind_name(k)) return k;
  throw std::invalid_argument("an evaluation job of unknown kind \"" + name + "\"");
}

}  // namespace

json to_json(const EvaluationJob& job) {
  return {{"target", job.target_text}, {"kind", kind_name(job.kind)}, {"packing", job.packing},
          {"test", job.test},          {"seed", job.seed},            {"particles", job.particles},
          {"curves", job.curves}};
}

EvaluationJob job_from_json(const json& j) {
  EvaluationJob job;
  job.target_text = j.at("target").get<std::string>();
  job.kind = kind_of(j.at("kind").get<std::string>());
  job.packing = j.at("packing").get<ParameterValues>();
  job.test = j.at("test").get<ParameterValues>();
  job.seed = j.at("seed").get<std::uint64_t>();
  job.particles = j.at("particles").get<std::uint64_t>();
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

std::string JobRunner::specimen_key(const EvaluationJob& job) {
  if (job.kind != JobKind::kTriaxial) return "";
  return library::hash_text(job.target_text) + json(job.packing).dump() + "#" + std::to_string(job.seed);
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
    if (job.kind == JobKind::kPacking) {
      lab::LabConfig lab = apply_parameters(target, job.packing);
      lab.specimen.seed = job.seed;
      const lab::PackResult r = lab::pack_specimen(lab);
      out.particles = std::int64_t(r.specimen.state.particles.size());
      out.steps = std::int64_t(r.compression.steps);
      out.results = pack_results(r);
    } else if (job.kind == JobKind::kFullSize) {
      // Packed here and tested on its own (not kept: a full-size specimen is large and used once).
      ParameterValues all = job.packing;
      all.insert(job.test.begin(), job.test.end());
      lab::LabConfig lab = apply_parameters(target, all);
      lab.specimen.particles = job.particles;
      lab.specimen.seed = job.seed;
      const lab::PackResult packed = lab::pack_specimen(lab);
      const StrengthOutcome s = strength_results(lab, packed.specimen);
      out.particles = std::int64_t(packed.specimen.state.particles.size());
      out.steps = std::int64_t(packed.compression.steps + s.steps);
      out.results = {{"e0", packed.void_ratio},
                     {"D_rel_pct", 100 * packed.relative_density},
                     {"phi_peak_deg", s.results["phi_peak_deg"]},
                     {"phi_cv_deg", s.results["phi_cv_deg"]},
                     {"psi_max_deg", s.results["psi_max_deg"]},
                     {"tests", s.results["tests"]},
                     {"packing_steps", packed.compression.steps},
                     {"packing_wall_s", packed.wall_s},
                     {"test_steps", s.steps}};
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
