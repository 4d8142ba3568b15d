#include "decks/lsdyna_triaxial_deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "decks/keyword_fields.hpp"
#include "decks/lsdyna_deck.hpp"
#include "decks/periodic_triaxial_input.hpp"
#include "lab/membrane_triaxial.hpp"
#include "lab/periodic_tests.hpp"
#include "measure/measure.hpp"
#include "step/simulation.hpp"

namespace soilunit::decks {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Set IDs, unique across set kinds (LS-DYNA numbers each kind on its own;
// unique ones read unambiguously in any release).
constexpr long long kGrainParts = 1, kPlateParts = 2, kMembraneParts = 3;
constexpr long long kBottomRing = 4, kTopRing = 5, kMembraneNodes = 6, kMembraneSegments = 7;
// Curve IDs.
constexpr long long kCellPressureCurve = 1, kPlateLoadCurve = 2, kPlateSpeedCurve = 3;

/// Part, section and material numbers: the species first (as the specimen
/// deck numbers them), then the apparatus.
struct Numbering {
  long long species = 0;
  long long bottom_plate() const { return species + 1; }
  long long top_plate() const { return species + 2; }
  long long membrane() const { return species + 3; }
};
constexpr long long kSphereSection = 1, kPlateSection = 2, kMembraneSection = 3;

/// The specimen in the chamber: carved from a periodic specimen, or a
/// cylinder-deposited one taken whole; radius_m touches the outermost sphere.
SimState chambered_grains(const lab::LabConfig& config, const lab::Specimen& specimen, double& radius_m) {
  if (specimen.state.domain.any_periodic())
    return lab::carve_cylinder(specimen.state, config.membrane.height_to_diameter, radius_m);
  SimState s = specimen.state;
  ParticleArrays& p = s.particles;
  double z_low = 1e300;
  radius_m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    z_low = std::min(z_low, p.z[i] - p.radius_m[i]);
    radius_m = std::max(radius_m, std::hypot(p.x[i], p.y[i]) + p.radius_m[i]);
  }
  for (std::size_t i = 0; i < p.size(); ++i) p.z[i] -= z_low;
  s.wall_contacts = WallContacts();
  s.walls.clear();
  return s;
}

std::string number_text(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

/// The rings of a square grid of (cells + 1)^2 nodes at height z_m.
struct PlateMesh {
  long long first_node = 0, first_shell = 0;
  int cells = 0;
  long long node(int i, int j) const { return first_node + (long long)(j) * (cells + 1) + i; }
};

struct MembraneMesh {
  long long first_node = 0, first_shell = 0;
  int sectors = 0, layers = 0;
  long long node(int sector, int ring) const { return first_node + (long long)(ring) * sectors + (sector % sectors); }
};

std::string node_line(long long id, double x, double y, double z) {
  return integer_field(id, 8, "NID") + real_field(x, 16, "X") + real_field(y, 16, "Y") + real_field(z, 16, "Z") + "\n";
}

std::string shell_line(long long id, long long part, long long n1, long long n2, long long n3, long long n4) {
  return card({integer("EID", id), integer("PID", part), integer("N1", n1), integer("N2", n2), integer("N3", n3),
               integer("N4", n4)},
              8);
}

std::string part_keyword(const std::string& heading, long long pid, long long secid, long long mid) {
  return "*PART\n" + text_field(heading, 70) + "\n" + card_header({"PID", "SECID", "MID"}) +
         card({integer("PID", pid), integer("SECID", secid), integer("MID", mid)});
}

/// Plates: ELFORM 2 (Belytschko-Tsay), two integration points. The membrane:
/// ELFORM 9 (fully integrated membrane, no bending), as *MAT_FABRIC needs.
std::string shell_section(long long secid, bool membrane, double thickness_m) {
  return "*SECTION_SHELL\n" + card_header({"SECID", "ELFORM", "SHRF", "NIP"}) +
         (membrane ? card({integer("SECID", secid), integer("ELFORM", 9)})
                   : card({integer("SECID", secid), integer("ELFORM", 2), blank(), integer("NIP", 2)})) +
         card_header({"T1", "T2", "T3", "T4"}) +
         card({real("T1", thickness_m), real("T2", thickness_m), real("T3", thickness_m), real("T4", thickness_m)});
}

std::string rigid_material(long long mid, const Species& m, int translation_constraint) {
  // CMO 1: global constraints; CON2 7: no rotation. Card 3 (local axes) blank.
  return "*MAT_RIGID\n" + card_header({"MID", "RO", "E", "PR"}) +
         card({integer("MID", mid), real("RO", m.density_kg_m3), real("E", m.youngs_modulus_Pa),
               real("PR", m.poisson_ratio)}) +
         card_header({"CMO", "CON1", "CON2"}) +
         card({real("CMO", 1), real("CON1", translation_constraint), real("CON2", 7)}) + "\n";
}

/// The membrane: an isotropic elastic fabric (only EA and PRBA; the fibre
/// and liner fields zero) whose compressive stresses are eliminated (CSE 1):
/// it wrinkles instead of carrying compression, as soilunit's tension-only
/// bonds do. Cards 4 and 5 (reference geometry, material axes) blank.
std::string fabric_material(long long mid, double density_kg_m3, double youngs_modulus_Pa) {
  return "*MAT_FABRIC\n" + card_header({"MID", "RO", "EA", "EB", "", "PRBA", "PRAB"}) +
         card({integer("MID", mid), real("RO", density_kg_m3), real("EA", youngs_modulus_Pa), real("EB", 0), blank(),
               real("PRBA", 1.0 / 3.0), real("PRAB", 0)}) +
         card_header({"GAB", "", "", "CSE", "EL", "PRL", "LRATIO", "DAMP"}) +
         card({real("GAB", 0), blank(), blank(), real("CSE", 1), real("EL", 0), real("PRL", 0), real("LRATIO", 0)}) +
         card_header({"AOPT", "FLC", "FAC", "ELA", "LNRC", "FORM", "FVOPT", "TSRFAC"}) +
         card({real("AOPT", 0), blank(), blank(), blank(), blank(), integer("FORM", 0), integer("FVOPT", 0)}) + "\n\n";
}

std::string part_set(long long sid, const std::vector<long long>& parts) {
  return "*SET_PART_LIST\n" + card_header({"SID"}) + card({integer("SID", sid)}) + id_lines(parts, "PID");
}
std::string node_set(long long sid, const std::vector<long long>& nodes) {
  return "*SET_NODE_LIST\n" + card_header({"SID"}) + card({integer("SID", sid)}) + id_lines(nodes, "NID");
}

std::string coupling(long long surface_parts, double friction, double rolling_friction, double damping) {
  // DES part set to surface part set; cards 1 and 2 only (no wear: card 3
  // and the scale factors of card 4 keep their defaults).
  return "*DEFINE_DE_TO_SURFACE_COUPLING\n" + card_header({"DESID", "SURFID", "DESTYP", "SURFTYP"}) +
         card({integer("DESID", kGrainParts), integer("SURFID", surface_parts), integer("DESTYP", 2),
               integer("SURFTYP", 0)}) +
         card_header({"FRICS", "FRICD", "DAMP", "BSORT"}) +
         card({real("FRICS", friction), real("FRICD", rolling_friction), real("DAMP", damping), integer("BSORT", 100)});
}

std::string curve(long long lcid, const std::vector<std::pair<double, double>>& points) {
  std::string out = "*DEFINE_CURVE\n" + card_header({"LCID", "SIDR", "SFA", "SFO", "OFFA", "OFFO", "DATTYP"}) +
                    card({integer("LCID", lcid), integer("SIDR", 0), real("SFA", 1), real("SFO", 1), real("OFFA", 0),
                          real("OFFO", 0), integer("DATTYP", 0)}) +
                    "$#                 A1                  O1\n";
  for (const auto& [a, o] : points) out += curve_point(a, o);
  return out;
}

std::string ascii_database(const char* keyword, double dt_s) {
  return std::string("*") + keyword + "\n" + card_header({"DT", "BINARY"}) +
         card({real("DT", dt_s), integer("BINARY", 1)});
}

}  // namespace

LsdynaTriaxialApparatus lsdyna_triaxial_apparatus(const lab::LabConfig& config, const lab::Specimen& specimen) {
  lsdyna_coefficients(config, config.test);  // the law has a card, before any work
  LsdynaTriaxialApparatus a;
  try {
    a.grains = chambered_grains(config, specimen, a.inner_radius_m);
  } catch (const InputError& e) {
    throw InputError(config.source, e.path(),
                     e.message() + " (LS-DYNA's triaxial deck is the membrane apparatus: it carves a cylinder)");
  }
  const ParticleArrays& p = a.grains.particles;
  double diameter_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    a.height_m = std::max(a.height_m, p.z[i] + p.radius_m[i]);
    diameter_sum += 2 * p.radius_m[i];
  }
  const lab::MembraneSpec& m = config.membrane.membrane;
  const double r_m = m.sphere_radius_m;
  a.membrane_thickness_m = 2 * r_m;
  a.membrane_youngs_modulus_Pa = lab::sheet_stiffness_N_m(m) / a.membrane_thickness_m;
  // A close hexagonal sheet of spheres holds one per 2 sqrt(3) r^2.
  a.membrane_density_kg_m3 =
      m.density_kg_m3 * 4.0 / 3.0 * kPi * r_m * r_m * r_m / (2 * std::sqrt(3.0) * r_m * r_m) / a.membrane_thickness_m;
  a.plate_thickness_m = diameter_sum / double(p.size());
  const double mid_radius = a.inner_radius_m + 0.5 * a.membrane_thickness_m;
  // Shells about as wide as the membrane is thick (soilunit's sleeve spheres
  // are as far apart); plate shells one grain radius wide.
  a.sectors = std::max(12, int(std::ceil(2 * kPi * mid_radius / a.membrane_thickness_m)));
  a.layers = std::max(4, int(std::ceil(a.height_m / a.membrane_thickness_m)));
  // The nodes on a polygon whose facets' middles lie at mid_radius: the
  // facets, not the corners, touch the outermost sphere.
  a.membrane_node_radius_m = mid_radius / std::cos(kPi / double(a.sectors));
  a.plate_half_width_m = a.membrane_node_radius_m + a.membrane_thickness_m;
  a.plate_cells = std::clamp(int(std::ceil(a.plate_half_width_m / (0.25 * a.plate_thickness_m))), 4, 200);

  SimModel model = config.model_for(config.test);
  model.gravity_m_s2 = Vec3::Zero();
  model.walls.clear();
  SimState s = a.grains;
  const double reach = 2 * a.inner_radius_m;
  s.domain = Domain();
  s.domain.origin_m = Vec3(-reach, -reach, -0.5 * a.height_m);
  s.domain.cell_m = Vec3(2 * reach, 2 * reach, 2 * a.height_m).asDiagonal();
  s.record_pair_forces = true;
  Simulation sim(std::move(model), std::move(s));
  a.time_step_s = sim.dt_s();
  a.own_pressure_Pa =
      average_stress(sim.state(), kPi * a.inner_radius_m * a.inner_radius_m * a.height_m).stress_Pa.trace() / 3.0;
  return a;
}

LsdynaTriaxialTiming lsdyna_triaxial_timing(const lab::LabConfig& config, const LsdynaTriaxialApparatus& apparatus,
                                            double confining_Pa) {
  const lab::GrainScale scale = lab::grain_scale(config.model_for(config.test), apparatus.grains);
  LsdynaTriaxialTiming t;
  t.start_pressure_Pa = std::clamp(apparatus.own_pressure_Pa, 0.05 * confining_Pa, confining_Pa);
  const double consolidation_rate =
      lab::strain_rate_for_inertial_number(config.membrane.consolidation_inertial_number, scale, confining_Pa);
  t.ramp_s = 0.01 / consolidation_rate;
  t.consolidated_s = 2 * t.ramp_s;
  t.shear_rate_1_s = config.triaxial.axial_strain_rate_1_s > 0
                         ? config.triaxial.axial_strain_rate_1_s
                         : lab::strain_rate_for_inertial_number(config.triaxial.inertial_number, scale, confining_Pa);
  t.plate_speed_m_s = t.shear_rate_1_s * apparatus.height_m;
  t.end_s = t.consolidated_s + config.triaxial.max_axial_strain / t.shear_rate_1_s;
  t.output_every_s = config.triaxial.record_every_strain / t.shear_rate_1_s;
  return t;
}

namespace {

std::string triaxial_file(const lab::LabConfig& config, const LsdynaTriaxialApparatus& a, double confining_Pa) {
  const PairCoefficients c = lsdyna_coefficients(config, config.test);
  const LsdynaTriaxialTiming t = lsdyna_triaxial_timing(config, a, confining_Pa);
  const ParticleArrays& p = a.grains.particles;
  const std::size_t species = config.specimen.grains.size();
  const Numbering ids{(long long)(species)};
  const lab::MembraneSpec& membrane = config.membrane.membrane;
  const double area_m2 = kPi * a.inner_radius_m * a.inner_radius_m;
  const double bottom_z = -0.5 * a.plate_thickness_m, top_z = a.height_m + 0.5 * a.plate_thickness_m;
  const double node_radius = a.membrane_node_radius_m;  // from the bottom plate's face to the top's

  PlateMesh bottom{(long long)(p.size()) + 1, (long long)(p.size()) + 1, a.plate_cells};
  const long long plate_nodes = (long long)(a.plate_cells + 1) * (a.plate_cells + 1);
  const long long plate_shells = (long long)(a.plate_cells) * a.plate_cells;
  PlateMesh top{bottom.first_node + plate_nodes, bottom.first_shell + plate_shells, a.plate_cells};
  MembraneMesh sleeve{top.first_node + plate_nodes, top.first_shell + plate_shells, a.sectors, a.layers};

  std::ostringstream d;
  d << "*KEYWORD\n*TITLE\n"
    << text_field("soilunit triaxial, " + number_text(confining_Pa) + " Pa (" + config.source + ", seed " +
                      std::to_string(config.specimen.seed) + "), " + std::to_string(p.size()) + " spheres, SI",
                  80)
    << "\n"
    << "$ Units: kg, m, s (N, Pa). The membrane apparatus (docs/decks.md, \"LS-DYNA triaxial deck\"):\n"
    << "$ consolidation 0-" << number_text(t.consolidated_s) << " s (cell pressure and top-plate load "
    << number_text(t.start_pressure_Pa) << " -> " << number_text(confining_Pa) << " Pa over "
    << number_text(t.ramp_s) << " s, then held),\n"
    << "$ shearing " << number_text(t.consolidated_s) << "-" << number_text(t.end_s) << " s: top plate down at "
    << number_text(t.plate_speed_m_s) << " m/s (axial strain rate " << number_text(t.shear_rate_1_s) << " 1/s) to "
    << number_text(config.triaxial.max_axial_strain) << " axial strain.\n"
    << "$ Specimen: radius " << number_text(a.inner_radius_m) << " m, height " << number_text(a.height_m)
    << " m, grains' own mean stress as carved " << number_text(a.own_pressure_Pa) << " Pa.\n"
    << "$ sigma_1: the grains' z force on the top plate (demfor) over V/H; V, H: inside the membrane (nodout).\n"
    << control_discrete_element_keyword(config, c)
    << "*CONTROL_TERMINATION\n" << card_header({"ENDTIM"}) << card({real("ENDTIM", t.end_s)})
    << "*CONTROL_TIMESTEP\n" << card_header({"DTINIT", "TSSFAC"})
    << card({real("DTINIT", a.time_step_s), real("TSSFAC", 0.9)})
    << "*DATABASE_BINARY_D3PLOT\n" << card_header({"DT"}) << card({real("DT", t.end_s / 50)})
    << "*DATABASE_BINARY_DEMFOR\n" << card_header({"DT"}) << card({real("DT", t.output_every_s)})
    << ascii_database("DATABASE_GLSTAT", t.output_every_s) << ascii_database("DATABASE_RBDOUT", t.output_every_s)
    << ascii_database("DATABASE_BNDOUT", t.output_every_s) << ascii_database("DATABASE_NODOUT", t.output_every_s)
    << "*DATABASE_HISTORY_NODE_SET\n" << card_header({"ID1"}) << card({integer("ID1", kMembraneNodes)});

  // Parts, sections, materials.
  for (std::size_t s = 0; s < species; ++s)
    d << part_keyword("species " + config.specimen.grains[s].material.name, (long long)(s + 1), kSphereSection,
                      (long long)(s + 1));
  d << part_keyword("bottom plate", ids.bottom_plate(), kPlateSection, ids.bottom_plate())
    << part_keyword("top plate", ids.top_plate(), kPlateSection, ids.top_plate())
    << part_keyword("membrane", ids.membrane(), kMembraneSection, ids.membrane());
  d << "*SECTION_SOLID\n" << card_header({"SECID", "ELFORM"})
    << card({integer("SECID", kSphereSection), integer("ELFORM", 1)})
    << shell_section(kPlateSection, false, a.plate_thickness_m)
    << shell_section(kMembraneSection, true, a.membrane_thickness_m);
  for (std::size_t s = 0; s < species; ++s) {
    const Species& m = config.specimen.grains[s].material;
    d << "*MAT_ELASTIC\n" << card_header({"MID", "RO", "E", "PR"})
      << card({integer("MID", (long long)(s + 1)), real("RO", m.density_kg_m3), real("E", m.youngs_modulus_Pa),
               real("PR", m.poisson_ratio)});
  }
  const Species& plate_material = config.specimen.grains[0].material;
  d << rigid_material(ids.bottom_plate(), plate_material, 7)  // fixed
    << rigid_material(ids.top_plate(), plate_material, 4)     // moves along z only
    << "$ The membrane: soilunit's sleeve as a sheet, E t = its sheet stiffness, nu 1/3, its mass per area.\n"
    << fabric_material(ids.membrane(), a.membrane_density_kg_m3, a.membrane_youngs_modulus_Pa);

  // Nodes: the spheres, the plates, the membrane.
  d << "*NODE\n$#   NID               X               Y               Z      TC      RC\n";
  for (std::size_t i = 0; i < p.size(); ++i) d << node_line((long long)(i + 1), p.x[i], p.y[i], p.z[i]);
  const double step = 2 * a.plate_half_width_m / a.plate_cells;
  for (const auto& [plate, z] : {std::pair{bottom, bottom_z}, std::pair{top, top_z}})
    for (int j = 0; j <= a.plate_cells; ++j)
      for (int i = 0; i <= a.plate_cells; ++i)
        d << node_line(plate.node(i, j), -a.plate_half_width_m + i * step, -a.plate_half_width_m + j * step, z);
  for (int k = 0; k <= a.layers; ++k)
    for (int j = 0; j < a.sectors; ++j) {
      const double theta = 2 * kPi * j / a.sectors;
      const double z = k == a.layers ? a.height_m : a.height_m * k / a.layers;
      d << node_line(sleeve.node(j, k), node_radius * std::cos(theta), node_radius * std::sin(theta), z);
    }
  d << "*ELEMENT_DISCRETE_SPHERE\n" << card_header({"NID", "PID", "MASS", "INERTIA", "RADIUS"});
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius_m[i], mass = p.mass_kg[i];
    d << card({integer("NID", (long long)(i + 1)), integer("PID", (long long)(p.species[i] + 1)), real("MASS", mass),
               real("INERTIA", 0.4 * mass * r * r), real("RADIUS", r)});
  }
  // Shells, numbered after the spheres. Node order sets the normal: the
  // bottom plate's up and the top plate's down (towards the grains), the
  // membrane's outwards, so the positive cell pressure pushes it in.
  d << "*ELEMENT_SHELL\n" << card_header({"EID", "PID", "N1", "N2", "N3", "N4"}, 8);
  long long eid = bottom.first_shell;
  for (int j = 0; j < a.plate_cells; ++j)
    for (int i = 0; i < a.plate_cells; ++i)
      d << shell_line(eid++, ids.bottom_plate(), bottom.node(i, j), bottom.node(i + 1, j), bottom.node(i + 1, j + 1),
                      bottom.node(i, j + 1));
  for (int j = 0; j < a.plate_cells; ++j)
    for (int i = 0; i < a.plate_cells; ++i)
      d << shell_line(eid++, ids.top_plate(), top.node(i, j), top.node(i, j + 1), top.node(i + 1, j + 1),
                      top.node(i + 1, j));
  for (int k = 0; k < a.layers; ++k)
    for (int j = 0; j < a.sectors; ++j) {
      d << shell_line(eid++, ids.membrane(), sleeve.node(j, k), sleeve.node(j + 1, k), sleeve.node(j + 1, k + 1),
                      sleeve.node(j, k + 1));
    }

  // Sets, the O-rings, the couplings.
  std::vector<long long> grain_parts, bottom_ring, top_ring, all_membrane;
  for (std::size_t s = 0; s < species; ++s) grain_parts.push_back((long long)(s + 1));
  for (int j = 0; j < a.sectors; ++j) {
    bottom_ring.push_back(sleeve.node(j, 0));
    top_ring.push_back(sleeve.node(j, a.layers));
  }
  for (int k = 0; k <= a.layers; ++k)
    for (int j = 0; j < a.sectors; ++j) all_membrane.push_back(sleeve.node(j, k));
  d << part_set(kGrainParts, grain_parts) << part_set(kPlateParts, {ids.bottom_plate(), ids.top_plate()})
    << part_set(kMembraneParts, {ids.membrane()}) << node_set(kBottomRing, bottom_ring) << node_set(kTopRing, top_ring)
    << node_set(kMembraneNodes, all_membrane);
  // The pressure's segments: the membrane shells' corners, in their order
  // (the normal outwards).
  d << "*SET_SEGMENT\n" << card_header({"SID"}) << card({integer("SID", kMembraneSegments)})
    << card_header({"N1", "N2", "N3", "N4"});
  for (int k = 0; k < a.layers; ++k)
    for (int j = 0; j < a.sectors; ++j)
      d << card({integer("N1", sleeve.node(j, k)), integer("N2", sleeve.node(j + 1, k)),
                 integer("N3", sleeve.node(j + 1, k + 1)), integer("N4", sleeve.node(j, k + 1))});
  d << "*CONSTRAINED_EXTRA_NODES_SET\n" << card_header({"PID", "NSID", "IFLAG"})
    << card({integer("PID", ids.bottom_plate()), integer("NSID", kBottomRing), integer("IFLAG", 0)})
    << "*CONSTRAINED_EXTRA_NODES_SET\n" << card_header({"PID", "NSID", "IFLAG"})
    << card({integer("PID", ids.top_plate()), integer("NSID", kTopRing), integer("IFLAG", 0)})
    << "$ Grains on the plates: the grains' own friction, rolling friction and damping.\n"
    << coupling(kPlateParts, combined_friction(c.mu_sliding, c.mu_jamming, config.law.friction_combination),
                c.mu_rolling, c.ndamp)
    << "$ Grains on the membrane: soilunit's membrane friction and damping, no rolling friction.\n"
    << coupling(kMembraneParts, membrane.friction, 0.0, membrane.contact_ndamp);

  // Loads and motion.
  const double far_s = 10 * t.end_s;  // curves run past the end
  d << "$ Cell pressure [Pa].\n"
    << curve(kCellPressureCurve, {{0, t.start_pressure_Pa}, {t.ramp_s, confining_Pa}, {far_s, confining_Pa}})
    << "$ Top plate's axial stress during consolidation [Pa, towards the grains]; off when shearing starts.\n"
    << curve(kPlateLoadCurve, {{0, -t.start_pressure_Pa},
                               {t.ramp_s, -confining_Pa},
                               {t.consolidated_s, -confining_Pa},
                               {t.consolidated_s + a.time_step_s, 0},
                               {far_s, 0}})
    << "$ Top plate's speed when shearing [m/s].\n"
    << curve(kPlateSpeedCurve, {{0, -t.plate_speed_m_s}, {far_s, -t.plate_speed_m_s}})
    << "*LOAD_SEGMENT_SET\n" << card_header({"SSID", "LCID", "SF", "AT"})
    << card({integer("SSID", kMembraneSegments), integer("LCID", kCellPressureCurve), real("SF", 1), real("AT", 0)})
    << "$ SF: the specimen's cross-section [m^2].\n"
    << "*LOAD_RIGID_BODY\n" << card_header({"PID", "DOF", "LCID", "SF"})
    << card({integer("PID", ids.top_plate()), integer("DOF", 3), integer("LCID", kPlateLoadCurve),
             real("SF", area_m2)})
    << "*BOUNDARY_PRESCRIBED_MOTION_RIGID\n"
    << card_header({"PID", "DOF", "VAD", "LCID", "SF", "VID", "DEATH", "BIRTH"})
    << card({integer("PID", ids.top_plate()), integer("DOF", 3), integer("VAD", 0), integer("LCID", kPlateSpeedCurve),
             real("SF", 1), blank(), blank(), real("BIRTH", t.consolidated_s)})
    << "*END\n";
  return d.str();
}

}  // namespace

EngineDeck lsdyna_triaxial_deck(const lab::LabConfig& config, const lab::Specimen& specimen) {
  const LsdynaTriaxialApparatus apparatus = lsdyna_triaxial_apparatus(config, specimen);
  EngineDeck deck;
  deck.engine = "lsdyna";
  for (const DeckRun& run : periodic_triaxial_runs(config, "lsdyna")) {
    DeckRun r;
    r.confining_Pa = run.confining_Pa;
    r.input = "triaxial_" + run.input.substr(run.input.find('_') + 1) + ".k";
    deck.files.push_back({r.input, triaxial_file(config, apparatus, r.confining_Pa)});
    deck.runs.push_back(r);
  }
  return deck;
}

}  // namespace soilunit::decks
