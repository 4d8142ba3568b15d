// Decks for LS-DYNA (docs/decks.md, "LS-DYNA"; the keyword layout, with its
// sources, in docs/lsdyna_keywords.md): the specimen as one keyword file in
// fixed 10-column fields, its spheres as *NODE and *ELEMENT_DISCRETE_SPHERE
// (mass, inertia, radius), one part, section and *MAT_ELASTIC per species,
// the report's law as *CONTROL_DISCRETE_ELEMENT (capillary card included),
// and the termination, time-step and output controls.
//
// LS-DYNA has no periodic boundary for discrete spheres, so its triaxial
// deck is the membrane apparatus (lsdyna_triaxial_deck.hpp). soilunit cannot
// run LS-DYNA, so the decks are checked field by field against the
// documented layout (tests/decks/lsdyna_deck_test.cpp), not by a run.
#pragma once

#include "core/materials.hpp"
#include "decks/engine_deck.hpp"
#include "lab/lab_config.hpp"
#include "lab/specimen.hpp"

namespace soilunit::decks {

/// The one set of coefficients *CONTROL_DISCRETE_ELEMENT holds for the
/// whole model: the stage's, which must be the same for every species pair.
/// std::invalid_argument naming the config (and the pairs and coefficient
/// where they differ) for a law LS-DYNA's card cannot hold: the lammps and
/// liggghts dialects, Hertz–Mindlin, or pairs that differ.
PairCoefficients lsdyna_coefficients(const lab::LabConfig& config, const lab::StageModel& stage);

/// The keyword *CONTROL_DISCRETE_ELEMENT, cards 1-3, for coefficients `c`
/// (lsdyna_coefficients).
std::string control_discrete_element_keyword(const lab::LabConfig& config, const PairCoefficients& c);

/// The specimen deck: specimen.k, the packed specimen under the test
/// stage's law, ENDTIM 0 (initialisation and the first output state; the
/// user confines the spheres and sets the run's end).
EngineDeck lsdyna_specimen_deck(const lab::LabConfig& config, const lab::Specimen& specimen);

}  // namespace soilunit::decks
