// Reading a scene written for another engine's dialect (docs/physics.md §8):
// which sub-models its "contact_law" names, and each species pair's
// parameters in that engine's terms. The keys a pair may hold are the
// chosen sub-models' (contact/submodels/registry.hpp), so a key of a model
// the scene did not choose fails with its path.
#pragma once

#include <vector>

#include "core/dialect.hpp"
#include "core/materials.hpp"
#include "io/json_reader.hpp"

namespace soilunit::config {

/// The dialect's part of "contact_law": normal, damping, tangential, rolling,
/// and limit_damping (lammps) or limitForce (liggghts), each optional; the
/// defaults: hooke, viscoelastic, linear_history, none (lammps);
/// hooke/stiffness, mass_scaled, history, none (liggghts); no limit.
SubModelChoice read_sub_model_choice(const Obj& law, Dialect dialect);

/// root["pair_defaults"] and root["pairs"] under a dialect: each pair is
/// pair_defaults overlaid by its own entry; a self pair not listed takes
/// pair_defaults, an unlike pair not listed the geometric mean of the two
/// self pairs (as LAMMPS mixes). Every parameter of the chosen sub-models
/// must be given.
std::vector<DialectPairParameters> read_dialect_pairs(const Obj& root, const SpeciesTable& table,
                                                      const ContactLawOptions& law);

}  // namespace soilunit::config
