// The pair contact coefficients in one table: for each, its key in scene,
// lab and target files, the member of PairCoefficients it fills, its unit,
// what values are allowed, how an unlike pair mixes it from the two self
// pairs, and whether a calibration target may tune it. The scene and lab
// readers, the model's validation, the target parser, the mixing rule and the
// results' provenance all read this table, so a new coefficient is one row
// here (plus its use in the law). docs/physics.md §2 defines each.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "core/materials.hpp"

namespace soilunit {

/// How an unlike pair's value comes from the self pairs' a and b.
enum class Mixing {
  kArithmetic,  ///< (a + b) / 2
  kGeometric,   ///< sqrt(a b): a frictionless species makes a frictionless pair
};

/// The values a coefficient may take: an interval, optionally without 0.
struct AllowedValues {
  double lo;
  double hi;
  bool lo_closed = true;
  bool hi_closed = true;
  bool nonzero = false;  ///< 0 is excluded (NormK: its sign picks the form)

  bool contains(double v) const;
  /// "in [0, 1]", "> 0", ">= 0", "non-zero" (plus the coefficient's note).
  std::string describe() const;
};

struct PairCoefficientInfo {
  const char* key;                   ///< in files: "NormK", "mu_sliding", ...
  double PairCoefficients::*member;  ///< where it lives
  const char* unit;                  ///< "-" when dimensionless
  const char* quantity;              ///< for messages: "the sliding friction coefficient"
  AllowedValues allowed;
  const char* note;                  ///< what the allowed values mean, or ""
  Mixing mixing;
  bool tunable;                      ///< a calibration target may free it
};

/// Every pair coefficient, in the order files and outputs list them.
const std::array<PairCoefficientInfo, 10>& pair_coefficient_table();

/// The row of `key`, or nullptr.
const PairCoefficientInfo* find_pair_coefficient(std::string_view key);

/// "KEY must be in [0, 1]" and the like, for error messages.
std::string allowed_message(const PairCoefficientInfo& info);

}  // namespace soilunit
