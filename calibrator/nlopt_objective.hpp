// An NLopt objective from any callable: NLopt takes a plain function and a
// data pointer, and every derivative-free search here (the campaign's
// stages, the surrogate's hyperparameters and its inverse) passes a
// std::function through it.
#pragma once

#include <functional>
#include <nlopt.hpp>
#include <vector>

namespace soilunit::calibrator {

using Objective = std::function<double(const std::vector<double>&)>;

/// Minimise `f` with `opt`; `f` must outlive the optimisation.
inline void set_min_objective(nlopt::opt& opt, Objective& f) {
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) { return (*static_cast<Objective*>(data))(x); },
      &f);
}

}  // namespace soilunit::calibrator
