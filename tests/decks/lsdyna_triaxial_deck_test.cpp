// The LS-DYNA triaxial deck (the membrane apparatus) parsed back (label
// unit). LS-DYNA cannot run here: every data line is cut by the layout that
// docs/lsdyna_keywords.md documents with its sources, every value is checked
// against the apparatus and the config, and the geometry is checked as a
// run would need it: the grains inside the membrane and between the plates,
// the shells' normals where the loads and contacts need them, the sets
// holding exactly their nodes and shells, the curves giving the stages.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "decks/engine_triaxial.hpp"
#include "lsdyna_layout.hpp"
#include "decks/lsdyna_triaxial_deck.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"
#include "lab/membrane.hpp"

namespace soilunit {
namespace {

using namespace lsdyna_layout;

// A binary specimen in a cell twice as tall as wide: the membrane test's
// carve takes a cylinder of H = 2 D from it.
constexpr const char* kBinary = R"({
  "specimen": {"particles": 500, "seed": 4, "cell_aspect": 2, "grains": [
    {"name": "big", "radius_m": 0.0025, "volume_fraction": 0.7, "density_kg_m3": 2650},
    {"name": "small", "radius_m": 0.0015, "volume_fraction": 0.3, "density_kg_m3": 2650}]},
  "packing": {"pressure_Pa": 20000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"confining_Pa": [70000, 140000], "max_axial_strain": 0.12, "record_every_strain": 0.002,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.45,
                                 "mu_rolling": 0.1}}
})";

struct Vec {
  double x = 0, y = 0, z = 0;
};
Vec minus(const Vec& a, const Vec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec cross(const Vec& a, const Vec& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

bool near(double a, double b, double relative) { return std::abs(a - b) <= relative * std::abs(b); }

class LsdynaTriaxialDeck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new lab::LabConfig(lab::parse_lab_config(kBinary, "binary.json"));
    specimen_ = new lab::Specimen(lab::pack_specimen(*config_).specimen);
  }
  static void TearDownTestSuite() {
    delete config_;
    delete specimen_;
  }
  static lab::LabConfig* config_;
  static lab::Specimen* specimen_;
};
lab::LabConfig* LsdynaTriaxialDeck::config_ = nullptr;
lab::Specimen* LsdynaTriaxialDeck::specimen_ = nullptr;

TEST_F(LsdynaTriaxialDeck, TheSpecimenSitsInsideTheMembraneBetweenThePlates) {
  const lab::LabConfig& config = *config_;
  const decks::LsdynaTriaxialApparatus a = decks::lsdyna_triaxial_apparatus(config, *specimen_);
  const ParticleArrays& p = a.grains.particles;
  ASSERT_GT(p.size(), 100u);
  ASSERT_LT(p.size(), specimen_->state.particles.size());  // carved
  double outermost = 0, lowest = 1e300, highest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    outermost = std::max(outermost, std::hypot(p.x[i], p.y[i]) + p.radius_m[i]);
    lowest = std::min(lowest, p.z[i] - p.radius_m[i]);
    highest = std::max(highest, p.z[i] + p.radius_m[i]);
  }
  // The membrane's inner face touches the outermost sphere, the bottom
  // plate's face the lowest (z = 0), the top plate's the highest; rounding
  // only (1e-12 of the size).
  EXPECT_NEAR(outermost, a.inner_radius_m, 1e-12 * a.inner_radius_m);
  EXPECT_NEAR(lowest, 0.0, 1e-12 * a.height_m);
  EXPECT_NEAR(highest, a.height_m, 1e-12 * a.height_m);
  // The carve keeps the membrane test's shape: H / D = 2 less a grain or two.
  EXPECT_GT(a.height_m / (2 * a.inner_radius_m), 1.6);
  EXPECT_LT(a.height_m / (2 * a.inner_radius_m), 2.4);
  // The membrane as soilunit's sleeve: E t its sheet stiffness, rho t its
  // spheres' mass per area of a close hexagonal sheet (one per 2 sqrt(3) r^2).
  const lab::MembraneSpec& m = config.membrane.membrane;
  EXPECT_DOUBLE_EQ(a.membrane_thickness_m, 2 * m.sphere_radius_m);
  EXPECT_NEAR(a.membrane_youngs_modulus_Pa * a.membrane_thickness_m, lab::sheet_stiffness_N_m(m),
              1e-12 * lab::sheet_stiffness_N_m(m));
  const double sphere_mass = m.density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(m.sphere_radius_m, 3);
  const double per_area = sphere_mass / (2 * std::sqrt(3.0) * m.sphere_radius_m * m.sphere_radius_m);
  EXPECT_NEAR(a.membrane_density_kg_m3 * a.membrane_thickness_m, per_area, 1e-12 * per_area);
  // The grains' own stress as carved is a fraction of the packing pressure
  // (the cut releases the outer layer), never more than it.
  EXPECT_GT(a.own_pressure_Pa, 0.0);
  EXPECT_LT(a.own_pressure_Pa, 20000.0);
}

TEST_F(LsdynaTriaxialDeck, TheStagesTakeTheConfigsRatesAndStrains) {
  const lab::LabConfig& config = *config_;
  const decks::LsdynaTriaxialApparatus a = decks::lsdyna_triaxial_apparatus(config, *specimen_);
  const lab::GrainScale g = lab::grain_scale(config.model_for(config.test), a.grains);
  for (double sigma3 : {70e3, 140e3}) {
    const decks::LsdynaTriaxialTiming t = decks::lsdyna_triaxial_timing(config, a, sigma3);
    // Inertial number I = rate d sqrt(rho / p) (GDR MiDi): the consolidation
    // ramp strains 1% at soilunit's consolidation I, shearing runs at the
    // shear I, both at the confinement, as soilunit's membrane test does.
    const double consolidation_rate =
        config.membrane.consolidation_inertial_number / (g.mean_diameter_m * std::sqrt(g.mean_density_kg_m3 / sigma3));
    const double shear_rate =
        config.triaxial.inertial_number / (g.mean_diameter_m * std::sqrt(g.mean_density_kg_m3 / sigma3));
    EXPECT_NEAR(t.ramp_s, 0.01 / consolidation_rate, 1e-12 * t.ramp_s);
    EXPECT_DOUBLE_EQ(t.consolidated_s, 2 * t.ramp_s);
    EXPECT_NEAR(t.shear_rate_1_s, shear_rate, 1e-12 * shear_rate);
    EXPECT_NEAR(t.plate_speed_m_s, shear_rate * a.height_m, 1e-12 * t.plate_speed_m_s);
    EXPECT_NEAR((t.end_s - t.consolidated_s) * t.shear_rate_1_s, 0.12, 1e-12);
    EXPECT_NEAR(t.output_every_s * t.shear_rate_1_s, 0.002, 1e-15);
    EXPECT_DOUBLE_EQ(t.start_pressure_Pa, std::clamp(a.own_pressure_Pa, 0.05 * sigma3, sigma3));
  }
}

TEST_F(LsdynaTriaxialDeck, EveryFieldIsWhereTheDocumentedLayoutPutsItAndHoldsItsValue) {
  const lab::LabConfig& config = *config_;
  const auto layout = documented_layout();
  const decks::EngineDeck deck = decks::triaxial_deck("lsdyna", config, *specimen_);
  const decks::LsdynaTriaxialApparatus a = decks::lsdyna_triaxial_apparatus(config, *specimen_);
  ASSERT_EQ(deck.files.size(), 2u);
  ASSERT_EQ(deck.runs.size(), 2u);
  EXPECT_EQ(deck.files[0].name, "triaxial_70000Pa.k");
  EXPECT_EQ(deck.files[1].name, "triaxial_140000Pa.k");
  const ParticleArrays& p = a.grains.particles;
  const long long n_species = 2, bottom_pid = 3, top_pid = 4, membrane_pid = 5;
  const double centre_radius = a.inner_radius_m + 0.5 * a.membrane_thickness_m;
  const double bottom_z = -0.5 * a.plate_thickness_m, top_z = a.height_m + 0.5 * a.plate_thickness_m;
  const std::size_t plate_nodes = std::size_t((a.plate_cells + 1) * (a.plate_cells + 1));
  const std::size_t membrane_nodes = std::size_t(a.sectors * (a.layers + 1));

  for (std::size_t file = 0; file < deck.files.size(); ++file) {
    const double sigma3 = deck.runs[file].confining_Pa;
    const decks::LsdynaTriaxialTiming t = decks::lsdyna_triaxial_timing(config, a, sigma3);
    const std::string& text = deck.files[file].text;
    SCOPED_TRACE(deck.files[file].name);
    EXPECT_EQ(text.rfind("*KEYWORD\n", 0), 0u);
    EXPECT_EQ(text.substr(text.size() - 5), "*END\n");
    std::map<long long, Vec> nodes;
    std::map<long long, std::vector<long long>> shells_of_part;
    std::map<long long, std::vector<long long>> shell_nodes;
    std::map<long long, std::vector<long long>> set_items;  // by set ID
    std::vector<std::pair<long long, long long>> extra_nodes;
    std::vector<std::vector<double>> couplings;  // SURFID, FRICS, FRICD, DAMP
    std::map<long long, std::vector<std::pair<double, double>>> curves;
    std::vector<long long> parts, rigid_con1;
    std::map<std::string, int> seen;
    std::size_t spheres = 0;
    for (const auto& [keyword, lines] : keyword_blocks(text)) {
      ++seen[keyword];
      if (keyword == "*KEYWORD" || keyword == "*END") continue;
      ASSERT_TRUE(layout.count(keyword)) << keyword << " is written but not documented";
      const Keyword& documented = layout.at(keyword);
      if (documented.repeated < 0) {
        ASSERT_EQ(lines.size(), documented.cards.size()) << keyword << ": one line per documented card";
      } else {
        ASSERT_GE(lines.size(), std::size_t(documented.repeated) + 1) << keyword;
      }
      long long current_set = 0, current_curve = 0;
      for (std::size_t k = 0; k < lines.size(); ++k) {
        const auto f = cut(lines[k], documented.card_of_line(k), keyword);
        if (keyword == "*TITLE") {
          EXPECT_NE(f.at("TITLE").find("binary.json, seed 4"), std::string::npos) << f.at("TITLE");
          EXPECT_NE(f.at("TITLE").find(std::to_string(int(sigma3)) + " Pa"), std::string::npos) << f.at("TITLE");
        } else if (keyword == "*CONTROL_TERMINATION") {
          EXPECT_NEAR(real_of(f, "ENDTIM"), t.end_s, k10ColumnTolerance * t.end_s);
        } else if (keyword == "*CONTROL_TIMESTEP") {
          EXPECT_NEAR(real_of(f, "DTINIT"), a.time_step_s, k10ColumnTolerance * a.time_step_s);
        } else if (keyword == "*DATABASE_GLSTAT" || keyword == "*DATABASE_RBDOUT" || keyword == "*DATABASE_BNDOUT" ||
                   keyword == "*DATABASE_NODOUT" || keyword == "*DATABASE_BINARY_DEMFOR") {
          EXPECT_NEAR(real_of(f, "DT"), t.output_every_s, k10ColumnTolerance * t.output_every_s) << keyword;
          if (keyword != "*DATABASE_BINARY_DEMFOR") EXPECT_EQ(integer_of(f, "BINARY"), 1) << keyword;
        } else if (keyword == "*DATABASE_BINARY_D3PLOT") {
          EXPECT_NEAR(real_of(f, "DT"), t.end_s / 50, k10ColumnTolerance * t.end_s / 50);
        } else if (keyword == "*DATABASE_HISTORY_NODE_SET") {
          EXPECT_EQ(integer_of(f, "ID1"), 6);
        } else if (keyword == "*PART" && k == 1) {
          const long long pid = integer_of(f, "PID");
          parts.push_back(pid);
          EXPECT_EQ(integer_of(f, "MID"), pid);
          EXPECT_EQ(integer_of(f, "SECID"), pid <= n_species ? 1 : pid == membrane_pid ? 3 : 2) << pid;
        } else if (keyword == "*SECTION_SHELL" && k == 0) {
          EXPECT_EQ(integer_of(f, "ELFORM"), 2);
          current_set = integer_of(f, "SECID");
        } else if (keyword == "*SECTION_SHELL" && k == 1) {
          const double thickness = current_set == 3 ? a.membrane_thickness_m : a.plate_thickness_m;
          for (const char* ti : {"T1", "T2", "T3", "T4"})
            EXPECT_NEAR(real_of(f, ti), thickness, k10ColumnTolerance * thickness) << ti;
        } else if (keyword == "*MAT_RIGID" && k == 0) {
          EXPECT_NEAR(real_of(f, "RO"), 2650, k10ColumnTolerance * 2650);
        } else if (keyword == "*MAT_RIGID" && k == 1) {
          EXPECT_EQ(real_of(f, "CMO"), 1.0);
          EXPECT_EQ(real_of(f, "CON2"), 7.0);
          rigid_con1.push_back((long long)(real_of(f, "CON1")));
        } else if (keyword == "*MAT_ELASTIC" && integer_of(f, "MID") == membrane_pid) {
          EXPECT_NEAR(real_of(f, "E"), a.membrane_youngs_modulus_Pa, k10ColumnTolerance * a.membrane_youngs_modulus_Pa);
          EXPECT_NEAR(real_of(f, "RO"), a.membrane_density_kg_m3, k10ColumnTolerance * a.membrane_density_kg_m3);
          EXPECT_NEAR(real_of(f, "PR"), 1.0 / 3.0, k10ColumnTolerance);
        } else if (keyword == "*NODE") {
          nodes[integer_of(f, "NID")] = {real_of(f, "X"), real_of(f, "Y"), real_of(f, "Z")};
        } else if (keyword == "*ELEMENT_DISCRETE_SPHERE") {
          const std::size_t i = spheres++;
          EXPECT_EQ(integer_of(f, "NID"), (long long)(i + 1));
          EXPECT_EQ(integer_of(f, "PID"), (long long)(p.species[i] + 1));
          EXPECT_NEAR(real_of(f, "RADIUS"), p.radius_m[i], k10ColumnTolerance * p.radius_m[i]);
          EXPECT_NEAR(real_of(f, "MASS"), p.mass_kg[i], k10ColumnTolerance * p.mass_kg[i]);
        } else if (keyword == "*ELEMENT_SHELL") {
          const long long eid = integer_of(f, "EID");
          EXPECT_GT(eid, (long long)(p.size())) << "shells are numbered after the spheres";
          shells_of_part[integer_of(f, "PID")].push_back(eid);
          shell_nodes[eid] = {integer_of(f, "N1"), integer_of(f, "N2"), integer_of(f, "N3"), integer_of(f, "N4")};
        } else if ((keyword == "*SET_PART_LIST" || keyword == "*SET_NODE_LIST" || keyword == "*SET_SHELL_LIST")) {
          if (k == 0) {
            current_set = integer_of(f, "SID");
            EXPECT_EQ(set_items.count(current_set), 0u) << "set " << current_set << " twice";
            set_items[current_set];
          } else {
            for (const FieldSpec& spec : documented.card_of_line(k))
              if (!f.at(spec.name).empty()) set_items[current_set].push_back(integer_of(f, spec.name));
          }
        } else if (keyword == "*CONSTRAINED_EXTRA_NODES_SET") {
          extra_nodes.push_back({integer_of(f, "PID"), integer_of(f, "NSID")});
        } else if (keyword == "*DEFINE_DE_TO_SURFACE_COUPLING" && k == 0) {
          EXPECT_EQ(integer_of(f, "DESID"), 1);
          EXPECT_EQ(integer_of(f, "DESTYP"), 2);
          EXPECT_EQ(integer_of(f, "SURFTYP"), 0);
          couplings.push_back({double(integer_of(f, "SURFID"))});
        } else if (keyword == "*DEFINE_DE_TO_SURFACE_COUPLING" && k == 1) {
          couplings.back().insert(couplings.back().end(),
                                  {real_of(f, "FRICS"), real_of(f, "FRICD"), real_of(f, "DAMP")});
        } else if (keyword == "*DEFINE_CURVE" && k == 0) {
          current_curve = integer_of(f, "LCID");
          EXPECT_EQ(real_of(f, "SFA"), 1.0);
          EXPECT_EQ(real_of(f, "SFO"), 1.0);
        } else if (keyword == "*DEFINE_CURVE") {
          curves[current_curve].push_back({real_of(f, "A1"), real_of(f, "O1")});
        } else if (keyword == "*LOAD_SHELL_SET") {
          EXPECT_EQ(integer_of(f, "ESID"), 7);
          EXPECT_EQ(integer_of(f, "LCID"), 1);
          EXPECT_EQ(real_of(f, "SF"), 1.0);
        } else if (keyword == "*LOAD_RIGID_BODY") {
          EXPECT_EQ(integer_of(f, "PID"), top_pid);
          EXPECT_EQ(integer_of(f, "DOF"), 3);
          EXPECT_EQ(integer_of(f, "LCID"), 2);
          const double area = M_PI * a.inner_radius_m * a.inner_radius_m;
          EXPECT_NEAR(real_of(f, "SF"), area, k10ColumnTolerance * area);
        } else if (keyword == "*BOUNDARY_PRESCRIBED_MOTION_RIGID") {
          EXPECT_EQ(integer_of(f, "PID"), top_pid);
          EXPECT_EQ(integer_of(f, "DOF"), 3);
          EXPECT_EQ(integer_of(f, "VAD"), 0);
          EXPECT_EQ(integer_of(f, "LCID"), 3);
          EXPECT_NEAR(real_of(f, "BIRTH"), t.consolidated_s, k10ColumnTolerance * t.consolidated_s);
        }
      }
    }
    for (const char* k : {"*CONTROL_DISCRETE_ELEMENT", "*NODE", "*ELEMENT_DISCRETE_SPHERE", "*ELEMENT_SHELL",
                          "*LOAD_SHELL_SET", "*LOAD_RIGID_BODY", "*BOUNDARY_PRESCRIBED_MOTION_RIGID"})
      EXPECT_EQ(seen[k], 1) << k;
    EXPECT_EQ(parts, (std::vector<long long>{1, 2, bottom_pid, top_pid, membrane_pid}));
    EXPECT_EQ(rigid_con1, (std::vector<long long>{7, 4}));  // bottom fixed, top along z
    EXPECT_EQ(spheres, p.size());

    // Nodes: the spheres' centres, then both plates, then the membrane.
    ASSERT_EQ(nodes.size(), p.size() + 2 * plate_nodes + membrane_nodes);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec& x = nodes.at((long long)(i + 1));
      EXPECT_NEAR(x.z, p.z[i], k16ColumnTolerance * std::abs(p.z[i]) + 1e-300);
    }
    std::set<long long> bottom_ring, top_ring, membrane_set;
    for (long long id = (long long)(p.size() + 2 * plate_nodes) + 1; id <= (long long)(nodes.size()); ++id) {
      const Vec& x = nodes.at(id);
      EXPECT_NEAR(std::hypot(x.x, x.y), centre_radius, 1e-9 * centre_radius) << id;
      EXPECT_GE(x.z, bottom_z - 1e-12);
      EXPECT_LE(x.z, top_z + 1e-12);
      membrane_set.insert(id);
      if (std::abs(x.z - bottom_z) < 1e-12) bottom_ring.insert(id);
      if (std::abs(x.z - top_z) < 1e-12) top_ring.insert(id);
    }
    EXPECT_EQ(bottom_ring.size(), std::size_t(a.sectors));
    EXPECT_EQ(top_ring.size(), std::size_t(a.sectors));
    // Sets hold exactly their items.
    auto as_set = [&](long long sid) { return std::set<long long>(set_items[sid].begin(), set_items[sid].end()); };
    EXPECT_EQ(as_set(1), (std::set<long long>{1, 2}));
    EXPECT_EQ(as_set(2), (std::set<long long>{bottom_pid, top_pid}));
    EXPECT_EQ(as_set(3), (std::set<long long>{membrane_pid}));
    EXPECT_EQ(as_set(4), bottom_ring);
    EXPECT_EQ(as_set(5), top_ring);
    EXPECT_EQ(as_set(6), membrane_set);
    EXPECT_EQ(as_set(7), std::set<long long>(shells_of_part[membrane_pid].begin(), shells_of_part[membrane_pid].end()));
    EXPECT_EQ(extra_nodes, (std::vector<std::pair<long long, long long>>{{bottom_pid, 4}, {top_pid, 5}}));

    // Shells: the plates cover the membrane's ends, and every normal points
    // where the contacts and the pressure need it.
    EXPECT_EQ(shells_of_part[bottom_pid].size(), std::size_t(a.plate_cells * a.plate_cells));
    EXPECT_EQ(shells_of_part[top_pid].size(), std::size_t(a.plate_cells * a.plate_cells));
    EXPECT_EQ(shells_of_part[membrane_pid].size(), std::size_t(a.sectors * a.layers));
    EXPECT_GT(a.plate_half_width_m, centre_radius + 0.5 * a.membrane_thickness_m);
    for (const auto& [pid, ids] : shells_of_part)
      for (long long eid : ids) {
        const std::vector<long long>& n = shell_nodes.at(eid);
        const Vec n1 = nodes.at(n[0]), n2 = nodes.at(n[1]), n4 = nodes.at(n[3]);
        const Vec normal = cross(minus(n2, n1), minus(n4, n1));
        if (pid == bottom_pid) {
          EXPECT_GT(normal.z, 0) << eid;
          EXPECT_NEAR(n1.z, bottom_z, 1e-12);
        } else if (pid == top_pid) {
          EXPECT_LT(normal.z, 0) << eid;
          EXPECT_NEAR(n1.z, top_z, 1e-12);
        } else {
          EXPECT_GT(normal.x * n1.x + normal.y * n1.y, 0) << "membrane shell " << eid << " faces inwards";
        }
      }

    // Couplings: the grains on the plates with their own law, on the
    // membrane with soilunit's membrane contact.
    ASSERT_EQ(couplings.size(), 2u);
    EXPECT_EQ(couplings[0], (std::vector<double>{2, 0.45, 0.1, 0.7}));
    EXPECT_EQ(couplings[1], (std::vector<double>{3, config.membrane.membrane.friction, 0,
                                                 config.membrane.membrane.contact_ndamp}));

    // Curves: the pressure rises from the grains' own stress to sigma_3 over
    // the ramp and holds; the plate's stress follows it until shearing, then
    // stops; the plate's speed is constant.
    const auto& pressure = curves[1];
    ASSERT_EQ(pressure.size(), 3u);
    EXPECT_EQ(pressure[0].first, 0.0);
    EXPECT_NEAR(pressure[0].second, t.start_pressure_Pa, k20ColumnTolerance * t.start_pressure_Pa);
    EXPECT_NEAR(pressure[1].first, t.ramp_s, k20ColumnTolerance * t.ramp_s);
    EXPECT_EQ(pressure[1].second, sigma3);
    EXPECT_EQ(pressure[2].second, sigma3);
    EXPECT_GT(pressure[2].first, t.end_s);
    const auto& plate = curves[2];
    ASSERT_EQ(plate.size(), 5u);
    EXPECT_NEAR(plate[0].second, -t.start_pressure_Pa, k20ColumnTolerance * t.start_pressure_Pa);
    EXPECT_EQ(plate[1].second, -sigma3);
    EXPECT_NEAR(plate[2].first, t.consolidated_s, k20ColumnTolerance * t.consolidated_s);
    EXPECT_EQ(plate[2].second, -sigma3);
    EXPECT_GT(plate[3].first, plate[2].first);
    EXPECT_LT(plate[3].first, t.consolidated_s + 2 * a.time_step_s);
    EXPECT_EQ(plate[3].second, 0.0);
    EXPECT_EQ(plate[4].second, 0.0);
    const auto& speed = curves[3];
    ASSERT_EQ(speed.size(), 2u);
    for (const auto& [time, v] : speed) EXPECT_NEAR(v, -t.plate_speed_m_s, k20ColumnTolerance * t.plate_speed_m_s);
    EXPECT_GT(speed[1].first, t.end_s);
    if (::testing::Test::HasFailure()) std::cout << text.substr(0, 4000);
  }
}

TEST_F(LsdynaTriaxialDeck, RefusesWhatItCannotCarveOrWrite) {
  // Too few spheres to carve a cylinder from: a clear InputError naming the config.
  const lab::LabConfig small = lab::parse_lab_config(R"({
    "specimen": {"particles": 40, "seed": 1, "grains": [{"name": "g", "radius_m": 0.002, "density_kg_m3": 2650}]},
    "packing": {"pressure_Pa": 10000}, "triaxial": {"confining_Pa": [50000]}})",
                                                     "small.json");
  const lab::Specimen tiny = lab::pack_specimen(small).specimen;
  try {
    decks::triaxial_deck("lsdyna", small, tiny);
    ADD_FAILURE() << "a deck was written around too few spheres";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "small.json");
    EXPECT_NE(std::string(e.what()).find("membrane apparatus"), std::string::npos) << e.what();
  }
  // A law with no LS-DYNA card, before any carving.
  lab::LabConfig lammps = *config_;
  lammps.law.dialect = Dialect::kLammps;
  EXPECT_THROW(decks::lsdyna_triaxial_apparatus(lammps, *specimen_), std::invalid_argument);
}

}  // namespace
}  // namespace soilunit
