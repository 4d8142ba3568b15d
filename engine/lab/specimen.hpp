// Specimens: a sphere assembly in a periodic cell, made once and reused by
// every test (packing is the expensive part: pack once, test many times).
//
// A specimen starts as a random "gas" (non-overlapping spheres at a low solid
// fraction, placed by random sequential addition from a seed), is compressed
// isotropically to a target pressure with packing-stage contact parameters
// (periodic_tests.hpp), and is then saved with everything a test needs to
// continue from it: species, radii, positions, the cell, and how it was made.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/materials.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

/// One grain size: its material, radius and share of the solid volume.
struct GrainClass {
  Species material;
  double radius_m = 0.0025;
  double volume_fraction = 1.0;  ///< of the solid volume, (0, 1]; the classes sum to 1
};

struct SpecimenSpec {
  std::vector<GrainClass> grains;  ///< one species each: 1 = monodisperse, 2 = binary
  std::size_t particles = 3000;
  std::uint64_t seed = 1;
  double initial_solid_fraction = 0.2;  ///< of the random gas, (0, 0.35]
  /// Height (z edge) over width of the periodic gas's cell, [0.5, 4]: 2 gives
  /// a specimen from which a membrane test can carve a cylinder of H = 2 D.
  double cell_aspect = 1.0;
};

/// Spheres per class: N_k proportional to phi_k / R_k^3, rounded so they sum to N.
std::vector<std::size_t> particles_per_class(const SpecimenSpec& spec);

/// A random non-overlapping gas in a periodic cell (square base, height
/// spec.cell_aspect times the width), at rest.
/// Deterministic for a given spec (std::mt19937_64 seeded with spec.seed).
SimState make_random_gas(const SpecimenSpec& spec);

/// A random non-overlapping gas at rest inside a vertical cylinder of radius
/// `container_radius_m` (axis z through the origin, floor at z = 0), as tall
/// as spec.initial_solid_fraction asks; the domain is a non-periodic box
/// around it. Deterministic for a given spec.
SimState make_cylinder_gas(const SpecimenSpec& spec, double container_radius_m);

/// Solid volume of the spheres [m^3] (overlaps not subtracted: they are a
/// small fraction of a percent at the stiffness of a soil model).
double solid_volume_m3(const SimState& state);
/// Void ratio e = V_void / V_solid of the periodic cell.
double void_ratio(const SimState& state);

/// Void ratio bounds for the numerical relative density (Eqn 3.4.3.1).
struct VoidRatioBounds {
  double e_max = 0.92;  ///< simple cubic (Lambe & Whitman)
  double e_min = 0.35;  ///< hexagonal close packing (Kummerfeld)
};
/// D_rel = (e_max - e) / (e_max - e_min), as a fraction (not percent).
double relative_density(double e, const VoidRatioBounds& bounds);

/// A saved specimen: species and state (positions, radii, cell), and the
/// record of how it was made (free-form JSON: spec, packing parameters,
/// the packing's measurements and wall time).
struct Specimen {
  std::vector<Species> species;
  SimState state;
  nlohmann::json provenance = nlohmann::json::object();
};

/// Scales a specimen geometrically by `factor` (positions, radii, cell):
/// under the linear law every dimensionless group is unchanged (k_N ~ K R,
/// m ~ R^3), so the scaled specimen is the same soil at another grain size
/// (report Sec. 3.3.5). Contact history is dropped.
void scale_specimen(Specimen& specimen, double factor);

/// Writes the specimen as JSON (doubles written to round-trip exactly),
/// atomically (a killed write never leaves a half file under the name).
void save_specimen(const std::filesystem::path& path, const Specimen& specimen);
/// Reads a specimen written by save_specimen; InputError naming the file and
/// key on anything malformed.
Specimen load_specimen(const std::filesystem::path& path);

}  // namespace soilunit::lab
