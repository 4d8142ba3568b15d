// A megascopic body (report Sec. 4.3): regions of soil units tiled into a
// container, composed into one model, and settled under gravity.
//
// Species: every region has its own copy of its unit's species (one per
// grain class), so a sphere's species names its region through any
// re-sorting of the particle arrays; the container's walls are one more
// species, last. Pair coefficients, with each unit's test-stage values:
//  - two species of one unit (in one region or two): that unit's own pair;
//  - species of two units: mix_pair_coefficients of their self pairs (the
//    documented rule; the report's law only: another engine's dialect has
//    no mixing rule here, and its units must all be one unit);
//  - the wall against a species: that species' self pair, with the sliding
//    friction set (and no jamming) where the scene gives the walls' own.
//    The wall species is the first region's first grain material: its bulk
//    modulus enters each wall spring with the grain's (core/walls.hpp's
//    image sphere), so with one material a grain meets the wall as it
//    meets its own kind, as in the lab's vessels.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "assembly/container.hpp"
#include "lab/deposition.hpp"
#include "lab/lab_config.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"

namespace soilunit::assembly {

/// One region and what fills it.
struct RegionFill {
  std::string name;
  RegionBox box;
  std::size_t unit = 0;  ///< index into AssemblySpec::units
};

/// A soil unit as the assembly uses it: its lab config (species, law, test
/// stage) and its packed periodic specimen (the tile).
struct AssemblyUnit {
  std::string label;  ///< for messages and the report ("soil unit 4", a file name)
  lab::LabConfig config;
  lab::Specimen tile;
  /// The tile's isotropic compression (one that stopped at its step limit
  /// short of its stop rule is refused unless the scene allows it).
  lab::CompressionResult tile_packing{};
  std::uint64_t tile_packing_max_steps = 0;  ///< the step limit it ran under
  double tile_void_ratio = 0;
};

struct SettleSettings {
  double gravity_m_s2 = 9.81;  ///< along -z
  double unbalanced_force_tolerance = 0.005;
  double kinetic_energy_tolerance = 1e-6;  ///< squared grain Froude number (lab/deposition.hpp)
  std::uint64_t check_every_steps = 500;
  std::uint64_t max_steps = 2'000'000;
  double local_damping = 0.0;  ///< Cundall non-viscous damping while settling, [0, 1)
  std::optional<double> wall_mu_sliding;  ///< the walls' sliding friction (default: each grain's own)
  /// (0, 1]: settle first with every contact's stiffness scaled by this (so
  /// a time step 1/sqrt(factor) longer), then again at the material's own.
  /// A stiff material at geostatic stresses spends its settling steps on
  /// gravity-driven rearrangement, whose duration does not depend on the
  /// stiffness; the body's equilibrium is still checked at its own.
  double soft_start_stiffness = 1.0;
  /// Cundall local damping in the stiffening stages, [0, 1) (in place of
  /// local_damping there). Each stiffening only releases elastic energy into
  /// a body that has already settled; left undamped at high friction it sets
  /// off rearrangements that take up to 10^5 steps per stage to die out (measured:
  /// a 1,960-sphere layer of Table 4.3.1.1's material at mu 0.6 spent 574,000
  /// steps in its stiffening stages, 57,500 with 0.7, porosity 0.0011 apart).
  double stiffening_local_damping = 0.7;
  /// Check the stop rule from the first chunk: a saved body (body_from_saved)
  /// lies at rest as it settled, so there is neither a fall nor a first
  /// motion to wait for (its tangential springs start unloaded).
  bool from_rest = false;
};

struct AssemblySpec {
  std::string source;  ///< the scene file, for messages
  Container container;
  std::vector<AssemblyUnit> units;
  std::vector<RegionFill> regions;
  SettleSettings settle;
};

struct Body {
  SimModel model;
  SimState state;
  std::vector<std::uint16_t> region_of_species;  ///< the wall species maps to regions.size()
  std::vector<std::size_t> unit_of_species;
  std::vector<double> radius_of_species_m;  ///< each grain class's radius (the wall species: its unit's first)
  std::uint16_t wall_species = 0;
  std::size_t spheres_tiled = 0;    ///< before seam overlaps were dropped
  std::size_t spheres_dropped = 0;  ///< at region and seam boundaries
  double time_step_s = 0;           ///< of the settling run (set by settle_body)
  std::uint64_t soft_start_steps = 0;  ///< of the soft stage (SettleSettings::soft_start_stiffness < 1)
  int soft_start_stages = 0;           ///< the stiffening stages after it, the last at the material's own
  double soft_start_time_step_s = 0;
};

/// The region of each model species as build_body numbers them: each
/// region's grain classes in turn, then the walls (regions.size()).
std::vector<std::uint16_t> region_of_species(const AssemblySpec& spec);

/// The particles the spec will tile, estimated before anything is allocated.
double expected_spheres(const AssemblySpec& spec);

/// The settling model (species, coefficients, walls, gravity, the units'
/// smallest time-step factor) with no sphere yet. std::invalid_argument
/// naming the unit on laws that cannot be mixed.
Body compose_body(const AssemblySpec& spec);

/// compose_body, and every region tiled from its unit's tile.
/// std::invalid_argument as compose_body, or naming a region with no sphere.
Body build_body(const AssemblySpec& spec);

/// compose_body with the spheres of a saved body (body.json, the specimen
/// format): the species must be the spec's, name by name, and every sphere
/// inside the container; std::invalid_argument saying which is not.
Body body_from_saved(const AssemblySpec& spec, const lab::Specimen& saved);

/// Settles the body under gravity until the stop rule of lab/deposition.hpp
/// holds (checks begin once the grains have started to move: a packed body
/// at rest has no kinetic energy before gravity has loaded it). With a soft
/// start, every stage must meet the rule in turn, and the result is the
/// last stage's (its steps counting all: max_steps bounds the sum).
/// A long settle's progress, at each check of the stop rule.
struct SettleProgress {
  int stage = 0;                  ///< 0: the soft stage (or the only one); the last is `stages`
  int stages = 0;                 ///< the stiffening stages after the soft one (0 without a soft start)
  double stiffness_factor = 1;    ///< this stage's NormK over the material's
  std::uint64_t steps_total = 0;  ///< of all stages so far
  lab::DepositionResult stage_result;  ///< this stage's check: its steps and the two ratios
};
using SettleObserver = std::function<void(const SettleProgress&)>;

lab::DepositionResult settle_body(Body& body, const SettleSettings& settings, const SettleObserver& observe = {});

}  // namespace soilunit::assembly
