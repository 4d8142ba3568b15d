// The flexible membrane of a triaxial specimen: a cylindrical sleeve of
// bonded spheres in a hexagonal array (report Sec. 3.3.2, Table 3.3.2.1,
// after Cil & Alshibli 2014), loaded by the cell pressure.
//
// The sleeve is a stack of rings of equal spheres, each ring turned half a
// spacing from the one below, so the centres triangulate the cylinder. Bonds
// on every triangle edge make the sleeve rigid in its own surface and free to
// bend; the cell pressure loads every triangle on its area (core/bonds.hpp),
// so it follows the sleeve as it barrels. The lowest ring is clamped to the
// bottom plate and the highest to the top plate (the O-rings of ASTM D2850):
// they are fixed particles moved with their plate.
//
// Volume: the triangles and the planes of the two clamped rings enclose the
// surface through the sphere centres exactly (divergence theorem); the volume
// inside the sleeve is that of the cylinder of equal volume made thinner by
// the sphere radius (exact for a right cylinder; a barrel's few per cent of
// bulge change it by a few parts in 10^4).
#pragma once

#include <cstdint>
#include <vector>

#include "core/materials.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

/// Table 3.3.2.1 (reference/triaxial_benchmark_cil_alshibli_2014.json).
struct MembraneSpec {
  double sphere_radius_m = 0.85e-3;
  double density_kg_m3 = 800.0;              ///< unit weight 7.85 kN/m^3 over g
  double contact_stiffness_N_m = 5e3;        ///< k_N of membrane contacts (with the grains and itself)
  double shear_stiffness_ratio = 1.0;        ///< k_T / k_N: Table 3.3.2.1 gives 5 kN/m for both
  double friction = 0.26;
  /// Normal bond stiffness per bond area [Pa/m] (Table 3.3.2.1 prints 1.0E+06
  /// kPa; read as a parallel-bond stiffness, PFC's convention): the bond
  /// spring is k_b = this * pi r^2.
  double bond_stiffness_Pa_m = 1e9;
  double bond_damping_ratio = 0.7;           ///< of critical, per bond
  double contact_ndamp = 0.7;                ///< NDAMP of membrane contacts
  /// Bonds carry tension only, and membrane spheres do not touch each other
  /// (their bonds hold them): a rubber sleeve wrinkles instead of carrying
  /// hoop compression. With the report's linear bonds and self-contacts,
  /// membrane spheres nesting into the grains' surface hollows compress the
  /// sleeve's hoops, and the hoops then take part of the cell pressure off
  /// the specimen (BENCHMARKS.md, membrane triaxial).
  bool wrinkles = true;
};

/// Spring of one bond [N/m].
double bond_spring_N_m(const MembraneSpec& spec);
/// In-plane stiffness of the bonded sheet, E t = 2 k_b / sqrt(3) [N/m]
/// (a triangular net of springs, Poisson's ratio 1/3): what to compare with a
/// latex membrane's Young's modulus times thickness.
double sheet_stiffness_N_m(const MembraneSpec& spec);

/// The sleeve's spheres by ring (bottom to top, counter-clockwise from +x).
struct MembraneLayout {
  std::vector<std::vector<ParticleId>> rings;
  double centre_radius_m = 0;  ///< radius of the ring centres as built
  double sphere_radius_m = 0;
  std::uint16_t species = 0;
};

/// Appends the sleeve to `state` (ids from first_id up) and its bonds and
/// faces to `model`: centres on radius inner_radius_m + r (the spheres touch a
/// cylinder of inner_radius_m from outside), axis z through the origin, lowest
/// ring at z_bottom_m and highest at z_top_m, both fixed. Ring spacing is at
/// least 2 r around and r sqrt(3) between rings, so no two spheres overlap;
/// bonds rest at the built distances (the sleeve starts unstressed).
MembraneLayout build_membrane(const MembraneSpec& spec, std::uint16_t species, double inner_radius_m,
                              double z_bottom_m, double z_top_m, ParticleId first_id, SimModel& model,
                              SimState& state);

struct MembraneGeometry {
  double centre_volume_m3 = 0;   ///< enclosed by the centre surface and the clamped rings' planes
  double lateral_area_m2 = 0;    ///< of the centre surface
  double height_m = 0;           ///< between the clamped rings
  double inner_volume_m3 = 0;    ///< inside the spheres: the centre surface offset inwards by their radius
};
/// Needs a fresh id map (the force stage keeps one).
MembraneGeometry membrane_geometry(const SimState& state, const MembraneLayout& layout);

/// Mean radius of each ring's centres about the axis and its mean height
/// (the barrel's profile), bottom to top.
struct RingProfile {
  double z_m = 0;
  double radius_m = 0;
};
std::vector<RingProfile> membrane_profile(const SimState& state, const MembraneLayout& layout);

}  // namespace soilunit::lab
