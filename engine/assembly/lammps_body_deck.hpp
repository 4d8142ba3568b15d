// The hand-over to LAMMPS (issue 25, item 4): an assembled body, before it
// settles, as a LAMMPS deck that settles it under gravity by soilunit's stop
// rule and dumps what `soilunit geostatic` reads back (docs/decks.md,
// "Assemblies"). The deck runs unchanged on any number of MPI ranks.
//
// The body's species are LAMMPS's atom types (the walls are not a type);
// every type pair has the body's pair in the lammps dialect (the report's
// law converted at the two species' radii, decks/lammps_deck.hpp), and each
// type meets every wall through its own fix wall/gran with that species'
// wall pair (a wall is infinitely heavy: the normal dashpot is the pair's
// at m_eff = m, not m/2). Curved walls are refused: LAMMPS's cylinder gives
// them another R_eff (docs/physics.md §8.3).
#pragma once

#include "assembly/body.hpp"
#include "decks/engine_deck.hpp"

namespace soilunit::assembly {

/// The files body.data and in.settle; in.settle runs until the stop rule
/// holds or max_steps, then writes settle.txt (steps, unbalanced-force
/// ratio, squared Froude number, converged 1 or 0) and body.dump (id, type,
/// radius, mass, position, velocity and the per-atom pair stress of LAMMPS's
/// compute stress/atom, pressure x volume; `soilunit geostatic` refuses a
/// dump whose settle.txt says 0). The unbalanced-force ratio's mean contact
/// force is the pairs' mean normal force (pair/local gives no tangential
/// part): a ratio at least soilunit's. std::invalid_argument for a
/// cylinder, or a law LAMMPS cannot express (naming the pair).
decks::EngineDeck lammps_body_deck(const Body& body, const Container& container, const SettleSettings& settle);

}  // namespace soilunit::assembly
