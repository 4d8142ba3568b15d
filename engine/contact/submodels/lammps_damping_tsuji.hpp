// LAMMPS pair granular `damping tsuji`: eta_n0 is read as the coefficient
// of restitution e, turned into a damping ratio by LAMMPS's sixth-order fit
// (Tsuji et al. 1992), and the dashpot is that times sqrt(m_eff k), k the
// normal model's current stiffness (docs/physics.md §8).
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct TsujiDamping {
  static constexpr const char* name = "tsuji";
  static constexpr SubModelKind kind = SubModelKind::kDamping;
  static constexpr std::array<SubModelParameter, 0> parameters{};
  /// LAMMPS's fit, evaluated as it does (powers as products).
  static double damping_ratio(double e) {
    const double e2 = e * e, e3 = e2 * e;
    return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * (e2 * e2) - 18.022 * (e2 * e3) +
           4.8218 * (e3 * e3);
  }
  /// p[1], the normal model's eta_n0, is e here.
  static Dashpots dashpots(const double* p, const DialectContact& c, const ElasticNormal& n) {
    return {damping_ratio(p[1]) * std::sqrt(c.m_eff_kg * n.stiffness_N_m)};
  }
};

}  // namespace soilunit::contact
