#include "lab/lab_config.hpp"

#include "core/memory_budget.hpp"


#include "contact/submodels/registry.hpp"
#include "io/dialect_reader.hpp"
#include "io/json_reader.hpp"

namespace soilunit::lab {
namespace {

using namespace config;

Keys stage_keys(std::initializer_list<std::string_view> extra) {
  Keys keys = {"pair_defaults", "pairs", "local_damping"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

StageModel read_stage(const Obj& o, const SpeciesTable& table, const ContactLawOptions& law) {
  StageModel m;
  if (law.dialect == Dialect::kLsDyna) m.pair_coefficients = read_pairs(o, table);
  else m.dialect_pairs = read_dialect_pairs(o, table, law);
  m.local_damping = o.number("local_damping", 0.0, {"local damping", 0.0, 1.0, true, false});
  return m;
}

void read_compression(const Obj& o, CompressionSettings& c) {
  c.stress_tolerance = o.number("stress_tolerance", c.stress_tolerance, {"the stress tolerance", 0.0, 0.5, false, true});
  c.unbalanced_force_tolerance = o.number("unbalanced_force_tolerance", c.unbalanced_force_tolerance,
                                          {"the unbalanced-force tolerance", 0.0, 1.0, false, true});
  c.inertial_number = o.number("inertial_number", c.inertial_number, {"the inertial number", 0.0, 0.1, false, true});
  c.max_steps = o.whole("max_steps", c.max_steps, 1, "max_steps");
}

std::vector<double> read_stresses(const Obj& o, const char* key, const char* what) {
  const json& list = o.array(key);
  if (list.empty()) o.fail(o.at(key), std::string("give at least one value (") + what + ")");
  std::vector<double> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const double v = o.checked_number(list[k], o.at(key) + "/" + std::to_string(k), positive(what));
    for (std::size_t j = 0; j < out.size(); ++j)
      if (out[j] == v)
        o.fail(o.at(key) + "/" + std::to_string(k), list[k].dump() + " is given twice (also at " + o.at(key) + "/" +
                                                        std::to_string(j) + "); each is tested once");
    out.push_back(v);
  }
  return out;
}

void read_membrane(const Obj& o, MembraneTriaxialSettings& t) {
  MembraneSpec& m = t.membrane;
  m.sphere_radius_m = o.number("sphere_radius_m", m.sphere_radius_m, positive("the membrane sphere radius"));
  m.density_kg_m3 = o.number("density_kg_m3", m.density_kg_m3, positive("the membrane density"));
  m.contact_stiffness_N_m =
      o.number("contact_stiffness_N_m", m.contact_stiffness_N_m, positive("the membrane contact stiffness"));
  m.shear_stiffness_ratio =
      o.number("shear_stiffness_ratio", m.shear_stiffness_ratio, positive("the membrane k_T / k_N"));
  m.friction = o.number("friction", m.friction, non_negative("the membrane friction"));
  m.bond_stiffness_Pa_m = o.number("bond_stiffness_Pa_m", m.bond_stiffness_Pa_m, positive("the bond stiffness"));
  m.bond_damping_ratio =
      o.number("bond_damping_ratio", m.bond_damping_ratio, {"the bond damping ratio", 0.0, 1.0, true, true});
  m.contact_ndamp = o.number("contact_NDAMP", m.contact_ndamp, {"NDAMP", 0.0, 1.0, true, true});
  m.wrinkles = o.boolean("wrinkles", m.wrinkles);
  t.height_to_diameter =
      o.number("height_to_diameter", t.height_to_diameter, {"the height-to-diameter ratio", 0.5, 4.0, true, true});
}

void read_triaxial(const Obj& root, const SpeciesTable& table, LabConfig& c) {
  const Obj tx = root.object("triaxial",
                             stage_keys({"confining_Pa", "max_axial_strain", "inertial_number", "axial_strain_rate_1_s",
                                         "record_every_strain", "consolidation", "apparatus", "membrane"}),
                             "triaxial");
  const std::string apparatus = tx.has("apparatus") ? tx.string("apparatus") : "periodic_cell";
  if (apparatus == "periodic_cell") {
    c.apparatus = TriaxialApparatus::kPeriodicCell;
    if (tx.has("membrane")) tx.fail(tx.at("membrane"), "applies to \"apparatus\": \"membrane\" only");
  } else if (apparatus == "membrane") {
    c.apparatus = TriaxialApparatus::kMembrane;
    if (tx.has("membrane")) read_membrane(tx.object("membrane", {"sphere_radius_m", "density_kg_m3",
                                                                  "contact_stiffness_N_m", "shear_stiffness_ratio",
                                                                  "friction", "bond_stiffness_Pa_m",
                                                                  "bond_damping_ratio", "contact_NDAMP", "wrinkles",
                                                                  "height_to_diameter"},
                                                     "membrane"),
                                          c.membrane);
  } else {
    tx.fail(tx.at("apparatus"), "\"" + apparatus + "\" is not allowed; use \"periodic_cell\" or \"membrane\"");
  }
  if (c.apparatus == TriaxialApparatus::kPeriodicCell && c.packing_method != PackingMethod::kIsotropicPeriodic)
    root.fail("/packing/method", "the periodic-cell triaxial test needs \"isotropic_periodic\" packing (a "
                                 "\"gravity_cylinder\" specimen is tested with \"apparatus\": \"membrane\")");
  c.test = read_stage(tx, table, c.law);
  if (tx.has("confining_Pa")) c.confining_Pa = read_stresses(tx, "confining_Pa", "a confining stress");
  c.triaxial.max_axial_strain = tx.number("max_axial_strain", c.triaxial.max_axial_strain,
                                          {"the final axial strain", 0.0, 0.5, false, true});
  c.triaxial.inertial_number =
      tx.number("inertial_number", c.triaxial.inertial_number, {"the inertial number", 0.0, 0.1, false, true});
  c.triaxial.axial_strain_rate_1_s =
      tx.number("axial_strain_rate_1_s", 0.0, non_negative("the axial strain rate (0: from inertial_number)"));
  c.triaxial.record_every_strain = tx.number("record_every_strain", c.triaxial.record_every_strain,
                                             {"the recording interval", 0.0, 0.05, false, true});
  if (tx.has("consolidation"))
    read_compression(tx.object("consolidation",
                               {"stress_tolerance", "unbalanced_force_tolerance", "inertial_number", "max_steps"},
                               "consolidation"),
                     c.consolidation);
  MembraneTriaxialSettings& mt = c.membrane;
  mt.stress_tolerance = c.consolidation.stress_tolerance;
  mt.unbalanced_force_tolerance = c.consolidation.unbalanced_force_tolerance;
  mt.consolidation_inertial_number = c.consolidation.inertial_number;
  mt.max_consolidation_steps = c.consolidation.max_steps;
}

void read_direct_shear(const Obj& root, const SpeciesTable& table, LabConfig& c) {
  const Obj ds = root.object("direct_shear",
                             stage_keys({"normal_stress_Pa", "inertial_number", "shear_speed_m_s", "max_displacement_m",
                                         "record_every_m", "flange_width_m", "gap_m", "loading"}),
                             "direct_shear");
  c.test = read_stage(ds, table, c.law);
  if (ds.has("normal_stress_Pa")) c.normal_stress_Pa = read_stresses(ds, "normal_stress_Pa", "a normal stress");
  DirectShearSettings& d = c.direct_shear;
  d.inertial_number = ds.number("inertial_number", d.inertial_number, {"the inertial number", 0.0, 0.1, false, true});
  d.shear_speed_m_s = ds.number("shear_speed_m_s", 0.0, non_negative("the shear speed (0: from inertial_number)"));
  d.max_displacement_m =
      ds.number("max_displacement_m", 0.0, non_negative("the shear travel (0: 10% of the box diameter)"));
  d.record_every_m = ds.number("record_every_m", 0.0, non_negative("the recording interval (0: travel / 200)"));
  d.flange_width_m = ds.number("flange_width_m", 0.0, non_negative("the extender width (0: travel + 2 diameters)"));
  d.gap_m = ds.number("gap_m", 0.0, non_negative("the opening between the rings"));
  if (ds.has("loading")) {
    const Obj ld = ds.object("loading",
                             {"stress_tolerance", "unbalanced_force_tolerance", "inertial_number", "max_steps"},
                             "loading");
    d.stress_tolerance = ld.number("stress_tolerance", d.stress_tolerance, {"the stress tolerance", 0.0, 0.5, false, true});
    d.unbalanced_force_tolerance = ld.number("unbalanced_force_tolerance", d.unbalanced_force_tolerance,
                                             {"the unbalanced-force tolerance", 0.0, 1.0, false, true});
    d.loading_inertial_number =
        ld.number("inertial_number", d.loading_inertial_number, {"the inertial number", 0.0, 0.1, false, true});
    d.max_loading_steps = ld.whole("max_steps", d.max_loading_steps, 1, "max_steps");
  }
}

}  // namespace

const char* apparatus_name(TriaxialApparatus a) {
  return a == TriaxialApparatus::kMembrane ? "membrane" : "periodic_cell";
}

const char* triaxial_test_name(TriaxialApparatus a) {
  return a == TriaxialApparatus::kMembrane ? "triaxial_membrane" : "triaxial_periodic";
}

std::vector<Species> LabConfig::species() const {
  std::vector<Species> out;
  for (const GrainClass& g : specimen.grains) out.push_back(g.material);
  return out;
}

SimModel LabConfig::model_for(const StageModel& stage) const {
  SimModel m;
  m.source = source;
  m.species = species();
  m.pair_coefficients = stage.pair_coefficients;
  m.dialect_pairs = stage.dialect_pairs;
  m.law = law;
  m.time_step_factor = time_step_factor;
  m.local_damping = stage.local_damping;
  return m;
}

LabConfig parse_lab_config(const std::string& text, const std::string& source) {
  const json doc = parse_strict(text, source);
  const Obj root(source, doc, "",
                 {"description", "specimen", "contact_law", "time_step_factor", "void_ratio_bounds", "packing",
                  "triaxial", "direct_shear"},
                 "a lab-test config");
  LabConfig c;
  c.source = source;

  const Obj sp =
      root.object("specimen", {"particles", "seed", "initial_solid_fraction", "cell_aspect", "grains"}, "specimen");
  c.specimen.particles = sp.whole("particles", 10, "the number of particles");
  if (const std::string why = particles_beyond_memory(c.specimen.particles); !why.empty())
    sp.fail(sp.at("particles"), std::to_string(c.specimen.particles) + " is not allowed: " + why);
  c.specimen.seed = sp.whole("seed", c.specimen.seed, 0, "the seed");
  c.specimen.initial_solid_fraction = sp.number("initial_solid_fraction", c.specimen.initial_solid_fraction,
                                                {"the initial solid fraction", 0.0, 0.35, false, true});
  c.specimen.cell_aspect =
      sp.number("cell_aspect", c.specimen.cell_aspect, {"the periodic cell's height over width", 0.5, 4.0, true, true});
  const json& grains = sp.array("grains");
  if (grains.empty() || grains.size() > 8) sp.fail(sp.at("grains"), "give 1 to 8 grain classes");
  SpeciesTable table;
  double fractions = 0;
  for (std::size_t k = 0; k < grains.size(); ++k) {
    const Obj g(source, grains[k], sp.at("grains") + "/" + std::to_string(k),
                {"name", "radius_m", "volume_fraction", "density_kg_m3", "youngs_modulus_Pa", "poisson_ratio"},
                "a grain class");
    GrainClass gc;
    gc.material.name = g.string("name");
    if (gc.material.name.empty() || table.index.count(gc.material.name))
      g.fail(g.at("name"), "\"" + gc.material.name + "\" is not allowed; grain names must be non-empty and unique");
    // At most 10 m: a grain is a soil particle (boulders stop near 1 m); 1e200
    // overflowed the step and the cell into messages about other things.
    gc.radius_m = g.number("radius_m", {"the radius [m]", 0.0, 10.0, false, true});
    if (grains.size() > 1 && !g.has("volume_fraction"))
      g.fail(g.at("name"), "grain class \"" + gc.material.name + "\" needs a \"volume_fraction\" (" +
                               std::to_string(grains.size()) + " classes: their fractions of the solid volume, summing to 1)");
    gc.volume_fraction = g.number("volume_fraction", 1.0, {"the volume fraction", 0.0, 1.0, false, true});
    gc.material.density_kg_m3 = g.number("density_kg_m3", gc.material.density_kg_m3, positive("the density"));
    gc.material.youngs_modulus_Pa =
        g.number("youngs_modulus_Pa", gc.material.youngs_modulus_Pa, positive("Young's modulus"));
    gc.material.poisson_ratio =
        g.number("poisson_ratio", gc.material.poisson_ratio, {"Poisson's ratio", 0.0, 0.5, true, false});
    fractions += gc.volume_fraction;
    table.index[gc.material.name] = std::uint16_t(k);
    table.species.push_back(gc.material);
    c.specimen.grains.push_back(gc);
  }
  if (std::abs(fractions - 1) > 1e-9)
    sp.fail(sp.at("grains"), "the volume fractions sum to " + format_number(fractions) + "; they must sum to 1");

  c.law = read_contact_law(root);
  // Lab configs derive the step from the normal stiffness (time_step_factor).
  if (c.law.dialect != Dialect::kLsDyna &&
      !contact::chosen_sub_model(c.law.dialect, c.law.sub_models, contact::SubModelKind::kNormal).stiffness_N_m)
    root.fail("/contact_law/normal", std::string("\"") +
                                         contact::chosen_sub_model(c.law.dialect, c.law.sub_models,
                                                                   contact::SubModelKind::kNormal).name +
                                         "\" has no constant stiffness to derive the lab tests' step from; use a "
                                         "linear normal model (hooke, hooke/stiffness)");
  if (c.law.normal_law != NormalLaw::kLinear)
    root.fail("/contact_law/normal", "\"hertz_mindlin\" is not supported by the lab tests yet; use \"linear\" (the "
                                     "cell servo's stiffness estimate reads the linear law's per-pair constants)");
  c.time_step_factor = root.number("time_step_factor", c.time_step_factor, {"time_step_factor", 0.0, 1.0, false, true});
  if (root.has("void_ratio_bounds")) {
    const Obj b = root.object("void_ratio_bounds", {"e_max", "e_min"}, "void_ratio_bounds");
    c.bounds.e_max = b.number("e_max", c.bounds.e_max, positive("e_max"));
    c.bounds.e_min = b.number("e_min", c.bounds.e_min, positive("e_min"));
    if (!(c.bounds.e_min < c.bounds.e_max))
      b.fail(b.path(), "e_min = " + format_number(c.bounds.e_min) + " must be below e_max = " + format_number(c.bounds.e_max));
  }

  const Obj pk = root.object("packing",
                             stage_keys({"method", "pressure_Pa", "stress_tolerance", "unbalanced_force_tolerance",
                                         "kinetic_energy_tolerance", "inertial_number", "max_steps", "container",
                                         "gravity_m_s2"}),
                             "packing");
  c.packing = read_stage(pk, table, c.law);
  const std::string method = pk.has("method") ? pk.string("method") : "isotropic_periodic";
  if (method == "isotropic_periodic") {
    c.packing_method = PackingMethod::kIsotropicPeriodic;
    for (const char* key : {"container", "gravity_m_s2", "kinetic_energy_tolerance"})
      if (pk.has(key)) pk.fail(pk.at(key), "applies to \"method\": \"gravity_cylinder\" only");
    c.packing_compression.pressure_Pa = pk.number("pressure_Pa", 10e3, positive("the packing pressure"));
    read_compression(pk, c.packing_compression);
  } else if (method == "gravity_cylinder") {
    c.packing_method = PackingMethod::kGravityCylinder;
    for (const char* key : {"pressure_Pa", "stress_tolerance", "inertial_number"})
      if (pk.has(key)) pk.fail(pk.at(key), "applies to \"method\": \"isotropic_periodic\" only");
    if (pk.has("container")) {
      const Obj box = pk.object("container", {"radius_m", "height_m"}, "container");
      c.container.radius_m = box.number("radius_m", c.container.radius_m, positive("the container radius"));
      c.container.height_m = box.number("height_m", c.container.height_m, positive("the container height"));
    }
    DepositionSettings& d = c.deposition;
    d.gravity_m_s2 = pk.number("gravity_m_s2", d.gravity_m_s2, {"gravity", 0.0, 1000.0, false, true});
    d.unbalanced_force_tolerance = pk.number("unbalanced_force_tolerance", d.unbalanced_force_tolerance,
                                             {"the unbalanced-force tolerance", 0.0, 1.0, false, true});
    d.kinetic_energy_tolerance = pk.number("kinetic_energy_tolerance", d.kinetic_energy_tolerance,
                                           {"the kinetic-energy tolerance", 0.0, 1.0, false, true});
    d.max_steps = pk.whole("max_steps", d.max_steps, 1, "max_steps");
  } else {
    pk.fail(pk.at("method"), "\"" + method + "\" is not allowed; use \"isotropic_periodic\" or \"gravity_cylinder\"");
  }

  c.has_triaxial = root.has("triaxial");
  c.has_direct_shear = root.has("direct_shear");
  if (c.has_triaxial && c.has_direct_shear)
    root.fail("/direct_shear", "give one test per file: \"triaxial\" or \"direct_shear\", not both");
  if (c.has_direct_shear && c.packing_method != PackingMethod::kGravityCylinder)
    root.fail("/packing/method", "the direct shear test fills its box by \"gravity_cylinder\" packing");
  if (c.has_triaxial) read_triaxial(root, table, c);
  if (c.has_direct_shear) read_direct_shear(root, table, c);
  // The dialects' walls are flat: periodic packing and the periodic cell only
  // (the membrane, the cylinder and the shear box need curved walls).
  if (c.law.dialect != Dialect::kLsDyna &&
      (c.packing_method != PackingMethod::kIsotropicPeriodic || c.has_direct_shear ||
       (c.has_triaxial && c.apparatus != TriaxialApparatus::kPeriodicCell)))
    root.fail("/contact_law/dialect", std::string("the ") + (c.law.dialect == Dialect::kLammps ? "lammps" : "liggghts") +
                                          " dialect runs the periodic lab tests only (\"isotropic_periodic\" "
                                          "packing, the \"periodic_cell\" triaxial): the dialects' wall law is the flat wall's, and "
                                          "the other tests need curved walls");
  return c;
}

LabConfig load_lab_config(const std::filesystem::path& path) {
  return parse_lab_config(config::read_input_file(path, "config"), path.string());
}

}  // namespace soilunit::lab
