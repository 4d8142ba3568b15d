#include "decks/lsdyna_deck.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "decks/keyword_fields.hpp"
#include "decks/periodic_triaxial_input.hpp"
#include "step/simulation.hpp"

namespace soilunit::decks {
namespace {

std::string short_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

bool same_coefficients(const PairCoefficients& a, const PairCoefficients& b) {
  return a.norm_k == b.norm_k && a.shear_k == b.shear_k && a.ndamp == b.ndamp && a.tdamp == b.tdamp &&
         a.mu_sliding == b.mu_sliding && a.mu_jamming == b.mu_jamming && a.mu_rolling == b.mu_rolling &&
         a.capillary_gamma_N_m == b.capillary_gamma_N_m && a.capillary_vol == b.capillary_vol &&
         a.capillary_angle_deg == b.capillary_angle_deg;
}

}  // namespace

std::string control_discrete_element_keyword(const lab::LabConfig& config, const PairCoefficients& c) {
  const double fric = combined_friction(c.mu_sliding, c.mu_jamming, config.law.friction_combination);
  const bool wet = c.capillary_gamma_N_m > 0;
  std::ostringstream d;
  d << "*CONTROL_DISCRETE_ELEMENT\n"
    << card_header({"NDAMP", "TDAMP", "FRICS", "FRICR", "NORMK", "SHEARK", "CAP", "MXNSC"})
    << card({real("NDAMP", c.ndamp), real("TDAMP", c.tdamp), real("FRICS", fric), real("FRICR", c.mu_rolling),
             real("NORMK", c.norm_k), real("SHEARK", c.shear_k), integer("CAP", wet ? 1 : 0), blank()})
    // The capillary card, always written: GAMMA, VOL, ANG are read only with CAP 1.
    // IGNORE 0: the packed specimen's overlaps carry its stress from the first step.
    << card_header({"GAMMA", "VOL", "ANG", "GAP", "", "IGNORE", "NBUF", "PARALLEL"})
    << card({real("GAMMA", c.capillary_gamma_N_m), real("VOL", c.capillary_vol), real("ANG", c.capillary_angle_deg),
             blank(), blank(), integer("IGNORE", 0), blank(), blank()})
    // FRICD = FRICS and no decay: one friction coefficient, as the report's law.
    << card_header({"LNORM", "LSHEAR", "", "FRICD", "DC", "NCRB", "BT", "DT"})
    << card({integer("LNORM", 0), integer("LSHEAR", 0), blank(), real("FRICD", fric), real("DC", 0), blank(),
             real("BT", 0), real("DT", 1e20)});
  return d.str();
}

PairCoefficients lsdyna_coefficients(const lab::LabConfig& config, const lab::StageModel& stage) {
  if (config.law.dialect != Dialect::kLsDyna)
    throw std::invalid_argument(config.source + ": the " +
                                std::string(config.law.dialect == Dialect::kLammps ? "lammps" : "liggghts") +
                                " dialect has no LS-DYNA form (*CONTROL_DISCRETE_ELEMENT holds the report's law); "
                                "calibrate in the lsdyna dialect");
  if (config.law.normal_law != NormalLaw::kLinear)
    throw std::invalid_argument(config.source + ": soilunit's Hertz-Mindlin option has no *CONTROL_DISCRETE_ELEMENT "
                                "field; LS-DYNA decks carry the linear law");
  const std::size_t n = config.specimen.grains.size();
  const PairCoefficients& first = stage.pair_coefficients.front();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b)
      if (!same_coefficients(stage.pair_coefficients[a * n + b], first))
        throw std::invalid_argument(config.source + ": species pair " + config.specimen.grains[a].material.name + "-" +
                                    config.specimen.grains[b].material.name + " has other coefficients than " +
                                    config.specimen.grains[0].material.name + "-" +
                                    config.specimen.grains[0].material.name +
                                    "; LS-DYNA's *CONTROL_DISCRETE_ELEMENT holds one set for the whole model");
  return first;
}

EngineDeck lsdyna_specimen_deck(const lab::LabConfig& config, const lab::Specimen& specimen) {
  const PairCoefficients c = lsdyna_coefficients(config, config.test);
  // The test stage's step (no servo here, so a loose specimen is written as it is).
  const double dt_s = Simulation(config.model_for(config.test), specimen.state).dt_s();
  const ParticleArrays& p = specimen.state.particles;
  const std::size_t species = config.specimen.grains.size();
  std::ostringstream d;
  d << "*KEYWORD\n*TITLE\n"
    << text_field("soilunit specimen (" + config.source + ", seed " + std::to_string(config.specimen.seed) + "), " +
                      std::to_string(p.size()) + " spheres, SI units",
                  80)
    << "\n"
    << "$ Units: kg, m, s (N, Pa). Packed by soilunit in a periodic cell (docs/decks.md, \"LS-DYNA\"):\n"
    << "$ LS-DYNA has no periodic boundary for discrete spheres; confine them before a run.\n"
    << "$ The test stage's contact law (the report's, which is LS-DYNA's):\n"
    << control_discrete_element_keyword(config, c)
    // ENDTIM 0: initialisation and the first state; set the run's end here.
    << "*CONTROL_TERMINATION\n" << card_header({"ENDTIM", "ENDCYC", "DTMIN", "ENDENG", "ENDMAS", "NOSOL"})
    << card({real("ENDTIM", 0)})
    << "$ soilunit's step for this law: " << deck_number(dt_s) << " s (its critical step, Eqn 2.4.1.4, times "
    << short_number(config.time_step_factor) << ")\n"
    << "*CONTROL_TIMESTEP\n" << card_header({"DTINIT", "TSSFAC"})
    << card({real("DTINIT", dt_s), real("TSSFAC", 0.9)})
    << "*DATABASE_BINARY_D3PLOT\n" << card_header({"DT"}) << card({real("DT", 100 * dt_s)})
    << "*DATABASE_GLSTAT\n" << card_header({"DT", "BINARY"}) << card({real("DT", 100 * dt_s), integer("BINARY", 1)});
  // One part, material and the shared section per species; part and material IDs are the species + 1.
  for (std::size_t s = 0; s < species; ++s) {
    const lab::GrainClass& g = config.specimen.grains[s];
    d << "*PART\n" << text_field("species " + g.material.name, 70) << "\n"
      << card_header({"PID", "SECID", "MID"})
      << card({integer("PID", (long long)(s + 1)), integer("SECID", 1), integer("MID", (long long)(s + 1))});
  }
  d << "*SECTION_SOLID\n" << card_header({"SECID", "ELFORM"}) << card({integer("SECID", 1), integer("ELFORM", 1)});
  for (std::size_t s = 0; s < species; ++s) {
    const Species& m = config.specimen.grains[s].material;
    d << "*MAT_ELASTIC\n" << card_header({"MID", "RO", "E", "PR"})
      << card({integer("MID", (long long)(s + 1)), real("RO", m.density_kg_m3), real("E", m.youngs_modulus_Pa),
               real("PR", m.poisson_ratio)});
  }
  // *NODE: I8, then the centre in three 16-column reals.
  d << "*NODE\n$#   NID               X               Y               Z      TC      RC\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    d << integer_field((long long)(i + 1), 8, "NID") << real_field(p.x[i], 16, "X") << real_field(p.y[i], 16, "Y")
      << real_field(p.z[i], 16, "Z") << "\n";
  d << "*ELEMENT_DISCRETE_SPHERE\n" << card_header({"NID", "PID", "MASS", "INERTIA", "RADIUS"});
  for (std::size_t i = 0; i < p.size(); ++i) {
    // soilunit's own mass and inertia (a solid sphere's, 2/5 m r^2).
    const double r = p.radius_m[i], mass = p.mass_kg[i];
    d << card({integer("NID", (long long)(i + 1)), integer("PID", (long long)(p.species[i] + 1)), real("MASS", mass),
               real("INERTIA", 0.4 * mass * r * r), real("RADIUS", r)});
  }
  d << "*END\n";
  EngineDeck deck;
  deck.engine = "lsdyna";
  deck.files.push_back({"specimen.k", d.str()});
  return deck;
}

}  // namespace soilunit::decks
