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

/// How a library row (Table 3.4.4.1) records a coefficient of a mixture.
enum class RowForm {
  kFirstPair,   ///< one number: the first species' self pair (the report gives one per soil)
  kPerSpecies,  ///< an array: each species' self pair (the report's "0.3 / 0.4")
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
  const char* row_key;               ///< its column in a library row ("ndamp", "sliding_friction", ...)
  RowForm row_form;
  int report_line;                   ///< its place among Table 3.4.4.1's coefficient lines, 1..; 0: not there
  const char* report_label;          ///< that line's label, or ""
};

/// Every pair coefficient, in the order files and outputs list them.
const std::array<PairCoefficientInfo, 10>& pair_coefficient_table();

/// The coefficients in the order of a library row's columns: Table
/// 3.4.4.1's lines first (by report_line), then the ones it lacks.
std::array<const PairCoefficientInfo*, 10> pair_coefficients_in_row_order();

/// The row of `key`, or nullptr.
const PairCoefficientInfo* find_pair_coefficient(std::string_view key);

/// "KEY must be in [0, 1]" and the like, for error messages.
std::string allowed_message(const PairCoefficientInfo& info);

}  // namespace soilunit
