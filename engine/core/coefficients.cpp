#include "core/coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace soilunit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string bound(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

// Allowed values: the physics of each coefficient (docs/physics.md §2). An
// infinite bound that is closed admits infinity (a friction coefficient may
// forbid sliding); NormK must be finite.
// Damping fractions past critical (1) and contact angles at or past 90 deg
// (no meniscus) have no meaning; ShearK = 0 would leave the tangential law
// without a spring, and NormK = 0 without a normal one.
const std::array<PairCoefficientInfo, 10> kTable = {{
    {"NormK", &PairCoefficients::norm_k, "- or N/m", "NormK", {-kInf, kInf, false, false, true},
     "> 0 (scale factor) or < 0 (|NormK| is k_N in N/m)", Mixing::kArithmetic, false,
     "normk", RowForm::kFirstPair, 6, "NormK"},
    {"ShearK", &PairCoefficients::shear_k, "-", "ShearK", {0.0, kInf, false, true}, "", Mixing::kArithmetic, true,
     "sheark", RowForm::kFirstPair, 7, "ShearK"},
    {"NDAMP", &PairCoefficients::ndamp, "-", "NDAMP", {0.0, 1.0}, "", Mixing::kArithmetic, true,
     "ndamp", RowForm::kFirstPair, 1, "NDAMP"},
    {"TDAMP", &PairCoefficients::tdamp, "-", "TDAMP", {0.0, 1.0}, "", Mixing::kArithmetic, true,
     "tdamp", RowForm::kFirstPair, 2, "TDAMP"},
    {"mu_sliding", &PairCoefficients::mu_sliding, "-", "the sliding friction coefficient", {0.0, kInf}, "",
     Mixing::kGeometric, true,
     "sliding_friction", RowForm::kPerSpecies, 3, "coefficient of sliding friction"},
    {"mu_jamming", &PairCoefficients::mu_jamming, "-", "the shear jamming coefficient", {0.0, kInf}, "",
     Mixing::kGeometric, true,
     "shear_jamming", RowForm::kPerSpecies, 5, "coefficient of shear jamming"},
    {"mu_rolling", &PairCoefficients::mu_rolling, "-", "the rolling friction coefficient", {0.0, kInf}, "",
     Mixing::kGeometric, true,
     "rolling_friction", RowForm::kPerSpecies, 4, "coefficient of rolling friction"},
    {"GAMMA_N_m", &PairCoefficients::capillary_gamma_N_m, "N/m", "the surface tension GAMMA", {0.0, kInf}, "",
     Mixing::kGeometric, false,
     "capillary_gamma_N_m", RowForm::kFirstPair, 0, ""},
    {"VOL", &PairCoefficients::capillary_vol, "-", "the bridge volume parameter VOL", {0.0, kInf}, "",
     Mixing::kArithmetic, false,
     "capillary_vol", RowForm::kFirstPair, 0, ""},
    {"ANG_deg", &PairCoefficients::capillary_angle_deg, "deg", "the contact angle ANG", {0.0, 90.0, true, false}, "",
     Mixing::kArithmetic, false,
     "capillary_angle_deg", RowForm::kFirstPair, 0, ""},
}};

}  // namespace

bool AllowedValues::contains(double v) const {
  if (nonzero && v == 0) return false;
  return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
}

std::string AllowedValues::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("in ") + (lo_closed ? "[" : "(") + bound(lo) + ", " + bound(hi) + (hi_closed ? "]" : ")");
  if (has_lo) return (lo_closed ? ">= " : "> ") + bound(lo);
  if (has_hi) return (hi_closed ? "<= " : "< ") + bound(hi);
  return nonzero ? "non-zero" : "finite";
}

const std::array<PairCoefficientInfo, 10>& pair_coefficient_table() { return kTable; }

std::array<const PairCoefficientInfo*, 10> pair_coefficients_in_row_order() {
  std::array<const PairCoefficientInfo*, 10> order;
  for (std::size_t k = 0; k < kTable.size(); ++k) order[k] = &kTable[k];
  std::stable_sort(order.begin(), order.end(), [](const PairCoefficientInfo* a, const PairCoefficientInfo* b) {
    const int la = a->report_line > 0 ? a->report_line : 1000, lb = b->report_line > 0 ? b->report_line : 1000;
    return la < lb;
  });
  return order;
}

const PairCoefficientInfo* find_pair_coefficient(std::string_view key) {
  for (const PairCoefficientInfo& info : kTable)
    if (key == info.key) return &info;
  return nullptr;
}

std::string allowed_message(const PairCoefficientInfo& info) {
  std::string s = std::string(info.key) + " must be " + info.allowed.describe();
  if (*info.note) s += std::string(": ") + info.note;
  return s;
}

PairCoefficients mix_pair_coefficients(const PairCoefficients& a, const PairCoefficients& b) {
  PairCoefficients m;
  for (const PairCoefficientInfo& info : kTable) {
    const double x = a.*info.member, y = b.*info.member;
    m.*info.member = info.mixing == Mixing::kArithmetic ? 0.5 * (x + y) : std::sqrt(x * y);
  }
  return m;
}

}  // namespace soilunit
