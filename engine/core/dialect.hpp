// Which engine's contact law a scene is written for (docs/physics.md §8),
// and a species pair's parameters in that engine's own terms.
//
// The default dialect is the report's (LS-DYNA's) law with its coefficients
// (core/materials.hpp). Another dialect composes the contact from named
// sub-models (engine/contact/submodels/registry.hpp): one normal, one
// damping, one tangential and one rolling model, each reading its parameters
// by position from its slot of DialectPairParameters, the way LAMMPS's pair
// granular keeps normal, tangential and rolling coefficient arrays.
#pragma once

#include <array>
#include <cstdint>

namespace soilunit {

enum class Dialect {
  kLsDyna,  ///< the report's law (LS-DYNA *CONTROL_DISCRETE_ELEMENT), the default
  kLammps,    ///< LAMMPS pair granular, as the engine computes it
  kLiggghts,  ///< LIGGGHTS pair gran, as the engine computes it
};

/// The sub-models a dialect scene uses: each an index into its kind's list in
/// the registry (contact/submodels/registry.hpp).
struct SubModelChoice {
  std::uint8_t normal = 0;
  std::uint8_t damping = 0;
  std::uint8_t tangential = 0;
  std::uint8_t rolling = 0;
  /// Clamp the total normal force at zero (LAMMPS's limit_damping,
  /// LIGGGHTS's limitForce); off by default, as in both.
  bool limit_damping = false;
};

/// Most parameters one sub-model reads.
inline constexpr std::size_t kSubModelParameterSlots = 4;

/// One species pair's parameters under a dialect, one slot per kind. The
/// normal slot also holds the damping coefficient (LAMMPS puts it there); the
/// damping model says only how that coefficient scales.
struct DialectPairParameters {
  std::array<double, kSubModelParameterSlots> normal{};
  std::array<double, kSubModelParameterSlots> tangential{};
  std::array<double, kSubModelParameterSlots> rolling{};
};

}  // namespace soilunit
