// The triaxial test as an LS-DYNA deck (docs/decks.md, "LS-DYNA triaxial
// deck"; every keyword's layout in docs/lsdyna_keywords.md). LS-DYNA has no
// periodic boundary for discrete spheres, so the deck is the membrane
// apparatus of the report (Sec. 3.3.2-3.3.3) and of soilunit's membrane test
// (lab/membrane_triaxial.hpp), one self-contained keyword file per
// confinement:
//   - the specimen: a cylinder carved from the periodic specimen (as
//     soilunit's membrane test carves it), or a cylinder-deposited specimen
//     taken whole, as *NODE and *ELEMENT_DISCRETE_SPHERE;
//   - two square rigid plates of shells (*MAT_RIGID): the bottom one fixed,
//     the top one free along z only;
//   - the membrane: a cylinder of membrane shells of an isotropic fabric
//     that wrinkles rather than carry compression (*MAT_FABRIC, CSE 1, as
//     soilunit's tension-only bonds), with the in-plane stiffness E t and the
//     mass per area of soilunit's bonded-sphere sleeve, its inner face
//     touching the outermost sphere, from one plate's face to the other's,
//     its edge rings tied to the plates (*CONSTRAINED_EXTRA_NODES_SET, the
//     O-rings);
//   - the grains meet plates and membrane through two
//     *DEFINE_DE_TO_SURFACE_COUPLING, the grains each other through
//     *CONTROL_DISCRETE_ELEMENT (the row's law);
//   - consolidation: the cell pressure (*LOAD_SEGMENT_SET on the membrane's
//     shells, a follower load) and the top plate's
//     load (*LOAD_RIGID_BODY) rise together from the carved specimen's own
//     mean stress to the confinement over the time soilunit's consolidation
//     rate takes to strain the specimen 1%, then hold as long again;
//   - shearing: the top plate moves down at the row's constant axial strain
//     rate (*BOUNDARY_PRESCRIBED_MOTION_RIGID) to the row's largest axial
//     strain, the cell pressure held;
//   - output: the plate's motion (rbdout) and reaction (bndout), the
//     membrane's nodes (nodout: the volume inside it), the coupling forces
//     (demfor: the grains' force on the top plate, sigma_1), glstat, d3plot.
// What differs from soilunit's own membrane test is in docs/decks.md.
#pragma once

#include "decks/engine_deck.hpp"
#include "lab/lab_config.hpp"
#include "lab/specimen.hpp"

namespace soilunit::decks {

/// The apparatus around the specimen, shared by every confinement's deck.
struct LsdynaTriaxialApparatus {
  SimState grains;  ///< axis z through the origin, the lowest sphere touching z = 0
  double inner_radius_m = 0;        ///< the membrane's inner face, touching the outermost sphere
  double height_m = 0;              ///< the highest sphere's top
  double membrane_thickness_m = 0;  ///< the diameter of soilunit's membrane spheres
  /// The membrane's nodes: a polygon of `sectors` sides whose facets' middle
  /// surface lies half a thickness outside the inner face.
  double membrane_node_radius_m = 0;
  double membrane_youngs_modulus_Pa = 0;  ///< E t = soilunit's sheet stiffness
  double membrane_density_kg_m3 = 0;      ///< rho t = the sleeve's mass per area
  double plate_thickness_m = 0;           ///< the grains' mean diameter
  double plate_half_width_m = 0;          ///< the square plates reach past the membrane
  int sectors = 0, layers = 0;            ///< membrane shells around and along the axis
  int plate_cells = 0;                    ///< shells along each plate edge
  double own_pressure_Pa = 0;             ///< mean stress of the specimen as carved
  double time_step_s = 0;                 ///< soilunit's step for the test stage's law
};

/// std::invalid_argument naming the config where the row's law has no
/// LS-DYNA card (lsdyna_coefficients) or the specimen is too small to carve.
LsdynaTriaxialApparatus lsdyna_triaxial_apparatus(const lab::LabConfig& config, const lab::Specimen& specimen);

/// The stages' times for one confinement [s].
struct LsdynaTriaxialTiming {
  double start_pressure_Pa = 0;  ///< the own mean stress, within [5% of the confinement, the confinement]
  double ramp_s = 0;             ///< pressure rise
  double consolidated_s = 0;     ///< end of consolidation (rise and hold), start of shearing
  double shear_rate_1_s = 0;     ///< engineering axial strain rate
  double plate_speed_m_s = 0;    ///< the top plate's speed, rate times height
  double end_s = 0;              ///< ENDTIM: shearing to the row's largest axial strain
  double output_every_s = 0;     ///< ASCII output: one point per record_every_strain
};
LsdynaTriaxialTiming lsdyna_triaxial_timing(const lab::LabConfig& config, const LsdynaTriaxialApparatus& apparatus,
                                            double confining_Pa);

/// One file per confinement, "triaxial_<P>Pa.k" (runs lists them; LS-DYNA
/// cannot run here, so nothing reads their output back).
EngineDeck lsdyna_triaxial_deck(const lab::LabConfig& config, const lab::Specimen& specimen);

}  // namespace soilunit::decks
