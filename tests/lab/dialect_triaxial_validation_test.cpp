// The periodic triaxial test in the lammps dialect against the report's law
// (label validation): the report's coefficients converted to LAMMPS's terms
// by contact::lammps_equivalent_of_report (docs/physics.md §8.4) give the
// same soil. One specimen (packed under the report's law) is sheared at
// 70 kPa under each law; the packing itself is repeated under each law from
// the same seed.
//
// What may differ: the conversion is exact in the spring, dashpot and cap
// constants; the laws still differ in the sliding velocity's lever arms (R
// against R - delta/2, 0.3% at 70 kPa here), the frame update's threshold
// and a capped force from zero history. Any such difference grows in a
// random assembly, so the two runs part after the first contacts rearrange:
// the comparison is of the macroscopic results, with tolerances from the
// scatter between seeds of the same 400-sphere test (below).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "contact/dialect_conversion.hpp"
#include "core/coefficients.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

json small_config() {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/configs/triaxial_periodic.json");
  json c = json::parse(in);
  c["specimen"]["particles"] = 400;
  c["triaxial"]["confining_Pa"] = {70000};
  c["triaxial"]["max_axial_strain"] = 0.08;
  return c;
}

/// A stage's pair_defaults in the lammps dialect, converted from the report's.
json lammps_stage(const json& report_stage, const lab::LabConfig& report) {
  PairCoefficients c;
  for (const auto& [key, value] : report_stage["pair_defaults"].items()) {
    const PairCoefficientInfo* info = find_pair_coefficient(key);
    c.*(info->member) = value.get<double>();
  }
  const Species& s = report.specimen.grains[0].material;
  const double r = report.specimen.grains[0].radius_m;
  const contact::LammpsEquivalent e = contact::lammps_equivalent_of_report(c, s, s, r, r, report.law);
  json out = report_stage;
  out["pair_defaults"] = {{"kn_N_m", e.pair.normal[0]},  {"eta_n0", e.pair.normal[1]},
                          {"kt_N_m", e.pair.tangential[0]}, {"xgammat", e.pair.tangential[1]},
                          {"mu_s", e.pair.tangential[2]},
                          // sds for both stages (one law per config): mu_roll 0 resists nothing
                          {"k_roll_N_m", e.pair.tangential[0]}, {"gamma_roll_N_s_m", 0.0},
                          {"mu_roll", c.mu_rolling}};
  return out;
}

TEST(DialectTriaxial, TheLammpsEquivalentGivesTheSameSoil) {
  const json report_json = small_config();
  const lab::LabConfig report = lab::parse_lab_config(report_json.dump(), "report.json");
  json lammps_json = report_json;
  lammps_json["contact_law"] = {{"dialect", "lammps"}, {"normal", "hooke"}, {"damping", "velocity"},
                                {"tangential", "linear_history"}, {"rolling", "sds"}, {"limit_damping", true}};
  lammps_json["packing"] = lammps_stage(report_json["packing"], report);
  lammps_json["triaxial"] = lammps_stage(report_json["triaxial"], report);
  const lab::LabConfig lammps = lab::parse_lab_config(lammps_json.dump(), "lammps.json");

  const lab::PackResult packed = lab::pack_specimen(report);
  const lab::PackResult packed_lammps = lab::pack_specimen(lammps);
  const lab::TriaxialTest a = lab::run_triaxial(report, packed.specimen, 70e3);
  const lab::TriaxialTest b = lab::run_triaxial(lammps, packed.specimen, 70e3);
  if (std::getenv("SOILUNIT_TEST_VERBOSE"))
    std::printf("  [measured] packing e: report %.10f lammps %.10f; phi_peak: report %.3f lammps %.3f deg; "
              "q_peak %.1f %.1f kPa; phi_cv %.3f %.3f\n",
              packed.void_ratio, packed_lammps.void_ratio, a.properties.phi_secant_deg, b.properties.phi_secant_deg,
              a.properties.q_peak_Pa / 1e3, b.properties.q_peak_Pa / 1e3, a.properties.phi_cv_deg,
              b.properties.phi_cv_deg);
  // Tolerances. Same specimen, so the peak differs only by the laws'
  // remaining differences (measured 2026-12-18: 0.07 deg, 0.4% in q_peak);
  // 1.0 deg is the cross-engine bound the library's verification asks, and
  // half the 2 deg that 400-sphere seeds scatter by (targets/quickstart.json).
  EXPECT_NEAR(b.properties.phi_secant_deg, a.properties.phi_secant_deg, 1.0);
  EXPECT_NEAR(b.properties.q_peak_Pa, a.properties.q_peak_Pa, 0.05 * a.properties.q_peak_Pa);
  // Post-peak the assemblies have parted (measured 0.64 deg in phi_cv).
  EXPECT_NEAR(b.properties.phi_cv_deg, a.properties.phi_cv_deg, 1.5);
  // The packings start alike and part within the first rearrangements:
  // seed 1 against seed 2 of this packing differ by 0.012 (the quickstart's
  // evaluations); measured between the laws, 0.012. 0.03 leaves room.
  EXPECT_NEAR(packed_lammps.void_ratio, packed.void_ratio, 0.03);
}

TEST(DialectTriaxial, ConversionRefusesWhatLammpsCannotExpress) {
  const Species s;
  PairCoefficients c;
  c.ndamp = 0, c.tdamp = 0.3;
  EXPECT_THROW(contact::lammps_equivalent_of_report(c, s, s, 0.0025, 0.0025, ContactLawOptions{}), std::invalid_argument);
  c.ndamp = 0.5, c.capillary_gamma_N_m = 0.07, c.capillary_vol = 0.01;
  EXPECT_THROW(contact::lammps_equivalent_of_report(c, s, s, 0.0025, 0.0025, ContactLawOptions{}), std::invalid_argument);
}

TEST(DialectTriaxial, ConversionKeepsTheReportsConstants) {
  Species s;  // the report's material: rho 2650, E 172.4 MPa, nu 0.17
  PairCoefficients c;
  c.norm_k = 1.0, c.shear_k = 0.9, c.ndamp = 0.7, c.tdamp = 0.4, c.mu_sliding = 0.3, c.mu_jamming = 0.1,
  c.mu_rolling = 0.1;
  const double r = 0.0025;
  const contact::LammpsEquivalent e = contact::lammps_equivalent_of_report(c, s, s, r, r, ContactLawOptions{});
  // Eqn 2.4.1.1 for like spheres: k_N = NormK K R / 2.
  const double k_n = s.bulk_modulus_Pa() * r / 2;
  const double m_eff = 0.5 * s.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(e.pair.normal[0], k_n, 1e-12 * k_n);
  EXPECT_NEAR(e.pair.normal[1], 2 * 0.7 * std::sqrt(m_eff * k_n), 1e-12);                 // eta_n
  EXPECT_NEAR(e.pair.tangential[0], 0.9 * k_n, 1e-12 * k_n);                                // k_t
  EXPECT_NEAR(e.pair.tangential[1], 0.4 / 0.7 * std::sqrt(0.9), 1e-12);                     // x_gamma_t = c_T / c_N
  EXPECT_NEAR(e.pair.tangential[2], 0.4, 1e-15);                                           // mu_s = 0.3 + 0.1 (additive)
  EXPECT_NEAR(e.pair.rolling[0], 0.9 * k_n, 1e-12 * k_n);                                   // k_roll = k_T
  EXPECT_EQ(e.pair.rolling[2], 0.1);
  EXPECT_TRUE(e.sub_models.limit_damping);  // the report's clamp
  // LIGGGHTS: the mass-scaled dashpots gamma = c / m_eff [1/s].
  const contact::LiggghtsEquivalent g = contact::liggghts_equivalent_of_report(c, s, s, r, r, ContactLawOptions{});
  EXPECT_NEAR(g.pair.normal[0], k_n, 1e-12 * k_n);
  EXPECT_NEAR(g.pair.normal[1], 0.9 * k_n, 1e-12 * k_n);
  EXPECT_NEAR(g.pair.normal[2], 2 * 0.7 * std::sqrt(k_n / m_eff), 1e-9 * std::sqrt(k_n / m_eff));
  EXPECT_NEAR(g.pair.normal[3], 2 * 0.4 * std::sqrt(0.9 * k_n / m_eff), 1e-9 * std::sqrt(k_n / m_eff));
  EXPECT_NEAR(g.pair.tangential[0], 0.4, 1e-15);
  EXPECT_EQ(g.pair.rolling[0], 0.1);
}

}  // namespace
}  // namespace soilunit
