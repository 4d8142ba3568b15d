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
#include <tuple>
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

/// What one triaxial file says, parsed by the documented layout.
struct ParsedDeck {
  std::map<std::string, int> seen;  // keyword -> how many
  std::map<long long, Vec> nodes;
  std::map<long long, double> sphere_radius;
  std::map<long long, long long> sphere_part;
  std::map<long long, std::vector<long long>> shells_of_part, shell_nodes;
  std::map<long long, std::pair<long long, long long>> part_section_material;  // PID -> SECID, MID
  std::map<long long, double> section_thickness;
  std::map<long long, long long> section_elform;
  std::set<long long> materials;
  std::map<long long, long long> rigid_con1;  // MID -> CON1
  std::map<long long, std::vector<long long>> part_sets, node_sets;
  std::map<long long, std::vector<std::vector<long long>>> segment_sets;
  std::vector<std::pair<long long, long long>> extra_nodes;  // PID, NSID
  std::vector<std::vector<double>> couplings;                // DESID, SURFID, FRICS, FRICD, DAMP
  std::map<long long, std::vector<std::pair<double, double>>> curves;
  std::vector<long long> curves_used, history_sets;
  std::map<std::string, std::map<std::string, std::string>> single;  // one-card keywords' fields
};

ParsedDeck parse(const std::string& text, const std::map<std::string, Keyword>& layout) {
  ParsedDeck d;
  for (const auto& [keyword, lines] : keyword_blocks(text)) {
    ++d.seen[keyword];
    if (keyword == "*KEYWORD" || keyword == "*END") {
      EXPECT_TRUE(lines.empty()) << keyword;
      continue;
    }
    if (!layout.count(keyword)) {
      ADD_FAILURE() << keyword << " is written but not documented";
      continue;
    }
    const Keyword& documented = layout.at(keyword);
    if (documented.repeated < 0) {
      EXPECT_EQ(lines.size(), documented.cards.size()) << keyword << ": one line per documented card";
      if (lines.size() != documented.cards.size()) continue;
    } else if (lines.size() < std::size_t(documented.repeated) + 1) {
      ADD_FAILURE() << keyword << ": no items";
      continue;
    }
    long long id = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const auto f = cut(lines[k], documented.card_of_line(k), keyword);
      if (documented.cards.size() == 1 && documented.repeated < 0) d.single[keyword] = f;
      if (keyword == "*NODE") {
        d.nodes[integer_of(f, "NID")] = {real_of(f, "X"), real_of(f, "Y"), real_of(f, "Z")};
      } else if (keyword == "*ELEMENT_DISCRETE_SPHERE") {
        d.sphere_radius[integer_of(f, "NID")] = real_of(f, "RADIUS");
        d.sphere_part[integer_of(f, "NID")] = integer_of(f, "PID");
      } else if (keyword == "*ELEMENT_SHELL") {
        const long long eid = integer_of(f, "EID");
        d.shells_of_part[integer_of(f, "PID")].push_back(eid);
        d.shell_nodes[eid] = {integer_of(f, "N1"), integer_of(f, "N2"), integer_of(f, "N3"), integer_of(f, "N4")};
      } else if (keyword == "*PART" && k == 1) {
        d.part_section_material[integer_of(f, "PID")] = {integer_of(f, "SECID"), integer_of(f, "MID")};
      } else if (keyword == "*SECTION_SOLID") {
        d.section_elform[integer_of(f, "SECID")] = integer_of(f, "ELFORM");
      } else if (keyword == "*SECTION_SHELL" && k == 0) {
        id = integer_of(f, "SECID");
        d.section_elform[id] = integer_of(f, "ELFORM");
        d.single["*SECTION_SHELL " + std::to_string(id)] = f;
      } else if (keyword == "*SECTION_SHELL" && k == 1) {
        for (const char* t : {"T2", "T3", "T4"}) EXPECT_EQ(f.at(t), f.at("T1")) << t;
        d.section_thickness[id] = real_of(f, "T1");
      } else if ((keyword == "*MAT_ELASTIC" || keyword == "*MAT_RIGID" || keyword == "*MAT_FABRIC") && k == 0) {
        id = integer_of(f, "MID");
        EXPECT_TRUE(d.materials.insert(id).second) << "material " << id << " twice";
        d.single[keyword + " " + std::to_string(id)] = f;
      } else if (keyword == "*MAT_RIGID" && k == 1) {
        EXPECT_EQ(real_of(f, "CMO"), 1.0);
        EXPECT_EQ(real_of(f, "CON2"), 7.0);  // no rotation
        d.rigid_con1[id] = (long long)(real_of(f, "CON1"));
      } else if (keyword == "*MAT_FABRIC" && k > 0) {
        d.single["*MAT_FABRIC card " + std::to_string(k + 1)] = f;
      } else if (keyword == "*SET_PART_LIST" || keyword == "*SET_NODE_LIST" || keyword == "*SET_SEGMENT") {
        if (k == 0) {
          id = integer_of(f, "SID");
          continue;
        }
        if (keyword == "*SET_SEGMENT") {
          d.segment_sets[id].push_back({integer_of(f, "N1"), integer_of(f, "N2"), integer_of(f, "N3"), integer_of(f, "N4")});
          continue;
        }
        auto& items = keyword == "*SET_PART_LIST" ? d.part_sets[id] : d.node_sets[id];
        for (const FieldSpec& spec : documented.card_of_line(k))
          if (!f.at(spec.name).empty()) items.push_back(integer_of(f, spec.name));
      } else if (keyword == "*CONSTRAINED_EXTRA_NODES_SET") {
        d.extra_nodes.push_back({integer_of(f, "PID"), integer_of(f, "NSID")});
      } else if (keyword == "*DEFINE_DE_TO_SURFACE_COUPLING" && k == 0) {
        d.couplings.push_back({double(integer_of(f, "DESID")), double(integer_of(f, "SURFID"))});
        EXPECT_EQ(integer_of(f, "DESTYP"), 2);   // part set
        EXPECT_EQ(integer_of(f, "SURFTYP"), 0);  // part set
      } else if (keyword == "*DEFINE_DE_TO_SURFACE_COUPLING" && k == 1) {
        d.couplings.back().insert(d.couplings.back().end(), {real_of(f, "FRICS"), real_of(f, "FRICD"), real_of(f, "DAMP")});
        EXPECT_EQ(integer_of(f, "BSORT"), 100);
      } else if (keyword == "*DEFINE_CURVE" && k == 0) {
        id = integer_of(f, "LCID");
        EXPECT_EQ(d.curves.count(id), 0u) << "curve " << id << " twice";
        for (const char* one : {"SFA", "SFO"}) EXPECT_EQ(real_of(f, one), 1.0) << one;
        for (const char* zero : {"OFFA", "OFFO"}) EXPECT_EQ(real_of(f, zero), 0.0) << zero;
        d.curves[id];
      } else if (keyword == "*DEFINE_CURVE") {
        d.curves[id].push_back({real_of(f, "A1"), real_of(f, "O1")});
      } else if (keyword == "*LOAD_SEGMENT_SET" || keyword == "*LOAD_RIGID_BODY" ||
                 keyword == "*BOUNDARY_PRESCRIBED_MOTION_RIGID") {
        d.curves_used.push_back(integer_of(f, "LCID"));
      } else if (keyword == "*DATABASE_HISTORY_NODE_SET") {
        d.history_sets.push_back(integer_of(f, "ID1"));
      }
    }
  }
  return d;
}

/// Each edge of the shells: how many shells share it.
std::map<std::pair<long long, long long>, int> edge_counts(const ParsedDeck& d, long long pid) {
  std::map<std::pair<long long, long long>, int> edges;
  for (long long eid : d.shells_of_part.at(pid)) {
    const std::vector<long long>& n = d.shell_nodes.at(eid);
    for (int c = 0; c < 4; ++c) {
      const long long a = n[std::size_t(c)], b = n[std::size_t((c + 1) % 4)];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  return edges;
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
  const long long bottom_pid = 3, top_pid = 4, membrane_pid = 5;
  const std::size_t plate_nodes = std::size_t((a.plate_cells + 1) * (a.plate_cells + 1));
  const std::size_t membrane_nodes = std::size_t(a.sectors * (a.layers + 1));
  const double t_m = a.membrane_thickness_m;
  // Geometry to rounding: 1e-12 of the specimen's size.
  const double eps = 1e-12 * a.height_m;

  for (std::size_t file = 0; file < deck.files.size(); ++file) {
    const double sigma3 = deck.runs[file].confining_Pa;
    const decks::LsdynaTriaxialTiming t = decks::lsdyna_triaxial_timing(config, a, sigma3);
    const std::string& text = deck.files[file].text;
    SCOPED_TRACE(deck.files[file].name);
    EXPECT_EQ(text.rfind("*KEYWORD\n", 0), 0u);
    EXPECT_EQ(text.substr(text.size() - 5), "*END\n");
    const ParsedDeck d = parse(text, layout);

    // Every keyword a run needs, once (or as often as its items).
    const std::map<std::string, int> expected = {
        {"*TITLE", 1}, {"*CONTROL_DISCRETE_ELEMENT", 1}, {"*CONTROL_TERMINATION", 1}, {"*CONTROL_TIMESTEP", 1},
        {"*DATABASE_BINARY_D3PLOT", 1}, {"*DATABASE_BINARY_DEMFOR", 1}, {"*DATABASE_GLSTAT", 1},
        {"*DATABASE_RBDOUT", 1}, {"*DATABASE_BNDOUT", 1}, {"*DATABASE_NODOUT", 1},
        {"*DATABASE_HISTORY_NODE_SET", 1}, {"*PART", 5}, {"*SECTION_SOLID", 1}, {"*SECTION_SHELL", 2},
        {"*MAT_ELASTIC", 2}, {"*MAT_RIGID", 2}, {"*MAT_FABRIC", 1}, {"*NODE", 1}, {"*ELEMENT_DISCRETE_SPHERE", 1},
        {"*ELEMENT_SHELL", 1}, {"*SET_PART_LIST", 3}, {"*SET_NODE_LIST", 3}, {"*SET_SEGMENT", 1},
        {"*CONSTRAINED_EXTRA_NODES_SET", 2}, {"*DEFINE_DE_TO_SURFACE_COUPLING", 2}, {"*DEFINE_CURVE", 3},
        {"*LOAD_SEGMENT_SET", 1}, {"*LOAD_RIGID_BODY", 1}, {"*BOUNDARY_PRESCRIBED_MOTION_RIGID", 1}};
    for (const auto& [k, n] : expected) EXPECT_EQ(d.seen.count(k) ? d.seen.at(k) : 0, n) << k;
    EXPECT_EQ(d.seen.size(), expected.size() + 2) << "a keyword not in the list (+ *KEYWORD, *END)";

    // References resolve: parts to sections and materials, elements to
    // parts and nodes, loads to curves, sets to what they are sets of.
    for (const auto& [pid, sm] : d.part_section_material) {
      EXPECT_TRUE(d.section_elform.count(sm.first)) << "part " << pid << ": section " << sm.first;
      EXPECT_TRUE(d.materials.count(sm.second)) << "part " << pid << ": material " << sm.second;
    }
    for (const auto& [nid, pid] : d.sphere_part) {
      EXPECT_TRUE(d.part_section_material.count(pid)) << "sphere " << nid;
      EXPECT_TRUE(d.nodes.count(nid)) << "sphere " << nid;
    }
    for (const auto& [pid, ids] : d.shells_of_part) {
      EXPECT_TRUE(d.part_section_material.count(pid)) << "shells of part " << pid;
      for (long long eid : ids)
        for (long long n : d.shell_nodes.at(eid)) EXPECT_TRUE(d.nodes.count(n)) << "shell " << eid;
    }
    for (long long lcid : d.curves_used) EXPECT_TRUE(d.curves.count(lcid)) << "curve " << lcid;
    for (const auto& c : d.couplings)
      for (int k : {0, 1}) EXPECT_TRUE(d.part_sets.count((long long)(c[std::size_t(k)]))) << "coupling set";
    for (const auto& [pid, nsid] : d.extra_nodes) EXPECT_TRUE(d.node_sets.count(nsid)) << nsid;
    EXPECT_EQ(d.history_sets, (std::vector<long long>{6}));
    EXPECT_TRUE(d.node_sets.count(6));
    for (const auto& [sid, items] : d.part_sets)
      for (long long pid : items) EXPECT_TRUE(d.part_section_material.count(pid)) << "part set " << sid;
    for (const auto& [sid, items] : d.node_sets)
      for (long long nid : items) EXPECT_TRUE(d.nodes.count(nid)) << "node set " << sid;

    // Controls, output and the title.
    EXPECT_NE(d.single.at("*TITLE").at("TITLE").find("binary.json, seed 4"), std::string::npos);
    EXPECT_NE(d.single.at("*TITLE").at("TITLE").find(std::to_string(int(sigma3)) + " Pa"), std::string::npos);
    EXPECT_NEAR(real_of(d.single.at("*CONTROL_TERMINATION"), "ENDTIM"), t.end_s, k10ColumnTolerance * t.end_s);
    EXPECT_NEAR(real_of(d.single.at("*CONTROL_TIMESTEP"), "DTINIT"), a.time_step_s, k10ColumnTolerance * a.time_step_s);
    EXPECT_EQ(real_of(d.single.at("*CONTROL_TIMESTEP"), "TSSFAC"), 0.9);
    for (const char* db : {"*DATABASE_GLSTAT", "*DATABASE_RBDOUT", "*DATABASE_BNDOUT", "*DATABASE_NODOUT"}) {
      EXPECT_NEAR(real_of(d.single.at(db), "DT"), t.output_every_s, k10ColumnTolerance * t.output_every_s) << db;
      EXPECT_EQ(integer_of(d.single.at(db), "BINARY"), 1) << db;
    }
    EXPECT_NEAR(real_of(d.single.at("*DATABASE_BINARY_DEMFOR"), "DT"), t.output_every_s,
                k10ColumnTolerance * t.output_every_s);
    EXPECT_NEAR(real_of(d.single.at("*DATABASE_BINARY_D3PLOT"), "DT"), t.end_s / 50, k10ColumnTolerance * t.end_s / 50);

    // Parts, sections, materials.
    const std::map<long long, std::pair<long long, long long>> parts = {
        {1, {1, 1}}, {2, {1, 2}}, {bottom_pid, {2, bottom_pid}}, {top_pid, {2, top_pid}}, {membrane_pid, {3, membrane_pid}}};
    EXPECT_EQ(d.part_section_material, parts);
    EXPECT_EQ(d.section_elform, (std::map<long long, long long>{{1, 1}, {2, 2}, {3, 9}}));
    EXPECT_EQ(integer_of(d.single.at("*SECTION_SHELL 2"), "NIP"), 2);
    EXPECT_NEAR(d.section_thickness.at(2), a.plate_thickness_m, k10ColumnTolerance * a.plate_thickness_m);
    EXPECT_NEAR(d.section_thickness.at(3), t_m, k10ColumnTolerance * t_m);
    EXPECT_EQ(d.rigid_con1, (std::map<long long, long long>{{bottom_pid, 7}, {top_pid, 4}}));  // fixed; along z
    for (long long mid : {bottom_pid, top_pid}) {
      const auto& f = d.single.at("*MAT_RIGID " + std::to_string(mid));
      const Species& s0 = config.specimen.grains[0].material;
      EXPECT_NEAR(real_of(f, "RO"), s0.density_kg_m3, k10ColumnTolerance * s0.density_kg_m3);
      EXPECT_NEAR(real_of(f, "E"), s0.youngs_modulus_Pa, k10ColumnTolerance * s0.youngs_modulus_Pa);
      EXPECT_NEAR(real_of(f, "PR"), s0.poisson_ratio, k10ColumnTolerance * s0.poisson_ratio);
    }
    const auto& fabric = d.single.at("*MAT_FABRIC " + std::to_string(membrane_pid));
    EXPECT_NEAR(real_of(fabric, "EA"), a.membrane_youngs_modulus_Pa, k10ColumnTolerance * a.membrane_youngs_modulus_Pa);
    EXPECT_NEAR(real_of(fabric, "RO"), a.membrane_density_kg_m3, k10ColumnTolerance * a.membrane_density_kg_m3);
    EXPECT_NEAR(real_of(fabric, "PRBA"), 1.0 / 3.0, k10ColumnTolerance);
    EXPECT_EQ(real_of(fabric, "EB"), 0.0);
    EXPECT_EQ(real_of(fabric, "PRAB"), 0.0);
    EXPECT_EQ(real_of(d.single.at("*MAT_FABRIC card 2"), "CSE"), 1.0);  // the sleeve wrinkles
    EXPECT_EQ(real_of(d.single.at("*MAT_FABRIC card 2"), "LRATIO"), 0.0);
    EXPECT_EQ(integer_of(d.single.at("*MAT_FABRIC card 3"), "FVOPT"), 0);

    // The spheres, read back from the deck: each inside the membrane's inner
    // face (the polygon's inscribed circle) and between the plates' faces.
    ASSERT_EQ(d.sphere_radius.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long long nid = (long long)(i + 1);
      const Vec& x = d.nodes.at(nid);
      const double r = d.sphere_radius.at(nid);
      EXPECT_EQ(d.sphere_part.at(nid), (long long)(p.species[i] + 1));
      EXPECT_NEAR(r, p.radius_m[i], k10ColumnTolerance * p.radius_m[i]);
      EXPECT_NEAR(x.x, p.x[i], k16ColumnTolerance * a.inner_radius_m);
      EXPECT_NEAR(x.y, p.y[i], k16ColumnTolerance * a.inner_radius_m);
      EXPECT_NEAR(x.z, p.z[i], k16ColumnTolerance * a.height_m);
      EXPECT_LE(std::hypot(x.x, x.y) + p.radius_m[i], a.inner_radius_m + eps) << "sphere " << nid;
      EXPECT_GE(x.z - p.radius_m[i], -eps) << "sphere " << nid;
      EXPECT_LE(x.z + p.radius_m[i], a.height_m + eps) << "sphere " << nid;
    }

    // Plates: square grids whose faces (half a thickness from their nodes)
    // are z = 0 and z = H, reaching past the membrane.
    ASSERT_EQ(d.nodes.size(), p.size() + 2 * plate_nodes + membrane_nodes);
    for (const auto& [pid, face_z, sign] : {std::tuple{bottom_pid, 0.0, 1.0}, std::tuple{top_pid, a.height_m, -1.0}}) {
      const auto edges = edge_counts(d, pid);
      double reach = 0;
      for (long long eid : d.shells_of_part.at(pid)) {
        const std::vector<long long>& n = d.shell_nodes.at(eid);
        const Vec n1 = d.nodes.at(n[0]), n2 = d.nodes.at(n[1]), n3 = d.nodes.at(n[2]), n4 = d.nodes.at(n[3]);
        for (const Vec& c : {n1, n2, n3, n4}) {
          EXPECT_NEAR(c.z + sign * 0.5 * d.section_thickness.at(2), face_z, eps + k10ColumnTolerance * a.plate_thickness_m);
          reach = std::max({reach, std::abs(c.x), std::abs(c.y)});
        }
        EXPECT_GT(sign * cross(minus(n2, n1), minus(n4, n1)).z, 0) << "plate shell " << eid << " faces away";
        EXPECT_GT(sign * cross(minus(n3, n2), minus(n1, n2)).z, 0) << "plate shell " << eid << " is twisted";
      }
      EXPECT_GE(reach, a.membrane_node_radius_m + 0.5 * t_m) << "the plate does not cover the membrane";
      // A plate is one piece: every inner edge shared by two shells, the
      // square's rim by one.
      int rim = 0;
      for (const auto& [edge, n] : edges) {
        EXPECT_LE(n, 2);
        rim += n == 1;
      }
      EXPECT_EQ(rim, 4 * a.plate_cells);
      EXPECT_EQ(d.shells_of_part.at(pid).size(), std::size_t(a.plate_cells * a.plate_cells));
    }

    // Membrane: nodes on the polygon from z = 0 to z = H; each facet's inner
    // face touches the inscribed circle of the inner radius; every normal
    // outwards; closed around, open at the ends (the rings tied to the plates).
    std::set<long long> bottom_ring, top_ring, membrane_set;
    for (long long id = (long long)(p.size() + 2 * plate_nodes) + 1; id <= (long long)(d.nodes.size()); ++id) {
      const Vec& x = d.nodes.at(id);
      EXPECT_NEAR(std::hypot(x.x, x.y), a.membrane_node_radius_m, k16ColumnTolerance * 10 * a.inner_radius_m) << id;
      EXPECT_GE(x.z, -eps);
      EXPECT_LE(x.z, a.height_m + eps);
      membrane_set.insert(id);
      if (std::abs(x.z) < eps) bottom_ring.insert(id);
      if (std::abs(x.z - a.height_m) < eps) top_ring.insert(id);
    }
    EXPECT_EQ(bottom_ring.size(), std::size_t(a.sectors));
    EXPECT_EQ(top_ring.size(), std::size_t(a.sectors));
    const auto& membrane_shells = d.shells_of_part.at(membrane_pid);
    EXPECT_EQ(membrane_shells.size(), std::size_t(a.sectors * a.layers));
    for (long long eid : membrane_shells) {
      const std::vector<long long>& n = d.shell_nodes.at(eid);
      const Vec n1 = d.nodes.at(n[0]), n2 = d.nodes.at(n[1]), n4 = d.nodes.at(n[3]);
      const Vec normal = cross(minus(n2, n1), minus(n4, n1));
      EXPECT_GT(normal.x * n1.x + normal.y * n1.y, 0) << "membrane shell " << eid << " faces inwards";
      const double facet_middle = 0.5 * std::hypot(n1.x + n2.x, n1.y + n2.y);
      EXPECT_NEAR(facet_middle - 0.5 * d.section_thickness.at(3), a.inner_radius_m,
                  k10ColumnTolerance * t_m + 1e-9 * a.inner_radius_m)
          << "membrane shell " << eid;
    }
    int open_edges = 0;
    for (const auto& [edge, n] : edge_counts(d, membrane_pid)) {
      EXPECT_LE(n, 2);
      if (n == 1) {
        ++open_edges;
        EXPECT_TRUE((bottom_ring.count(edge.first) && bottom_ring.count(edge.second)) ||
                    (top_ring.count(edge.first) && top_ring.count(edge.second)))
            << "an open edge inside the membrane";
      }
    }
    EXPECT_EQ(open_edges, 2 * a.sectors);

    // Sets hold exactly their items; the pressure's segments are the
    // membrane's shells, corner for corner.
    auto as_set = [](const std::vector<long long>& v) { return std::set<long long>(v.begin(), v.end()); };
    EXPECT_EQ(as_set(d.part_sets.at(1)), (std::set<long long>{1, 2}));
    EXPECT_EQ(as_set(d.part_sets.at(2)), (std::set<long long>{bottom_pid, top_pid}));
    EXPECT_EQ(as_set(d.part_sets.at(3)), (std::set<long long>{membrane_pid}));
    EXPECT_EQ(as_set(d.node_sets.at(4)), bottom_ring);
    EXPECT_EQ(as_set(d.node_sets.at(5)), top_ring);
    EXPECT_EQ(as_set(d.node_sets.at(6)), membrane_set);
    std::vector<std::vector<long long>> shells;
    for (long long eid : membrane_shells) shells.push_back(d.shell_nodes.at(eid));
    EXPECT_EQ(d.segment_sets.at(7), shells);
    EXPECT_EQ(d.extra_nodes, (std::vector<std::pair<long long, long long>>{{bottom_pid, 4}, {top_pid, 5}}));

    // Couplings: the grains on the plates with their own law, on the
    // membrane with soilunit's membrane contact.
    ASSERT_EQ(d.couplings.size(), 2u);
    EXPECT_EQ(d.couplings[0], (std::vector<double>{1, 2, 0.45, 0.1, 0.7}));
    EXPECT_EQ(d.couplings[1], (std::vector<double>{1, 3, config.membrane.membrane.friction, 0,
                                                   config.membrane.membrane.contact_ndamp}));

    // Loads and motion.
    const auto& load = d.single.at("*LOAD_SEGMENT_SET");
    EXPECT_EQ(integer_of(load, "SSID"), 7);
    EXPECT_EQ(integer_of(load, "LCID"), 1);
    EXPECT_EQ(real_of(load, "SF"), 1.0);
    EXPECT_EQ(real_of(load, "AT"), 0.0);
    const auto& plate_load = d.single.at("*LOAD_RIGID_BODY");
    EXPECT_EQ(integer_of(plate_load, "PID"), top_pid);
    EXPECT_EQ(integer_of(plate_load, "DOF"), 3);
    EXPECT_EQ(integer_of(plate_load, "LCID"), 2);
    const double area = M_PI * a.inner_radius_m * a.inner_radius_m;
    EXPECT_NEAR(real_of(plate_load, "SF"), area, k10ColumnTolerance * area);
    const auto& motion = d.single.at("*BOUNDARY_PRESCRIBED_MOTION_RIGID");
    EXPECT_EQ(integer_of(motion, "PID"), top_pid);
    EXPECT_EQ(integer_of(motion, "DOF"), 3);
    EXPECT_EQ(integer_of(motion, "VAD"), 0);
    EXPECT_EQ(integer_of(motion, "LCID"), 3);
    EXPECT_EQ(real_of(motion, "SF"), 1.0);
    EXPECT_NEAR(real_of(motion, "BIRTH"), t.consolidated_s, k10ColumnTolerance * t.consolidated_s);

    // Curves: times rising, from 0 to past the end; the pressure rises from
    // the grains' own stress to sigma_3 over the ramp and holds; the plate's
    // stress follows it until shearing, then stops; the plate's speed is
    // constant.
    for (const auto& [lcid, points] : d.curves) {
      ASSERT_GE(points.size(), 2u) << "curve " << lcid;
      EXPECT_EQ(points.front().first, 0.0) << "curve " << lcid;
      EXPECT_GT(points.back().first, t.end_s) << "curve " << lcid;
      for (std::size_t k = 1; k < points.size(); ++k) EXPECT_GT(points[k].first, points[k - 1].first) << lcid;
    }
    const auto& pressure = d.curves.at(1);
    ASSERT_EQ(pressure.size(), 3u);
    EXPECT_NEAR(pressure[0].second, t.start_pressure_Pa, k20ColumnTolerance * t.start_pressure_Pa);
    EXPECT_NEAR(pressure[1].first, t.ramp_s, k20ColumnTolerance * t.ramp_s);
    EXPECT_EQ(pressure[1].second, sigma3);
    EXPECT_EQ(pressure[2].second, sigma3);
    const auto& plate = d.curves.at(2);
    ASSERT_EQ(plate.size(), 5u);
    EXPECT_NEAR(plate[0].second, -t.start_pressure_Pa, k20ColumnTolerance * t.start_pressure_Pa);
    EXPECT_NEAR(plate[1].first, t.ramp_s, k20ColumnTolerance * t.ramp_s);
    EXPECT_EQ(plate[1].second, -sigma3);
    EXPECT_NEAR(plate[2].first, t.consolidated_s, k20ColumnTolerance * t.consolidated_s);
    EXPECT_EQ(plate[2].second, -sigma3);
    EXPECT_LT(plate[3].first, t.consolidated_s + 2 * a.time_step_s);
    EXPECT_EQ(plate[3].second, 0.0);
    EXPECT_EQ(plate[4].second, 0.0);
    const auto& speed = d.curves.at(3);
    ASSERT_EQ(speed.size(), 2u);
    for (const auto& [time, v] : speed) EXPECT_NEAR(v, -t.plate_speed_m_s, k20ColumnTolerance * t.plate_speed_m_s);
    if (::testing::Test::HasFailure()) std::cout << text.substr(0, 4000);
  }
}

TEST_F(LsdynaTriaxialDeck, ACylinderDepositedSpecimenIsTakenWhole) {
  // A specimen that is not periodic (as gravity deposition into a cylinder
  // leaves it): no carve, only lowered onto the bottom plate.
  const decks::LsdynaTriaxialApparatus carved = decks::lsdyna_triaxial_apparatus(*config_, *specimen_);
  lab::Specimen deposited = *specimen_;
  deposited.state = carved.grains;
  for (double& z : deposited.state.particles.z) z += 0.01;
  const decks::LsdynaTriaxialApparatus a = decks::lsdyna_triaxial_apparatus(*config_, deposited);
  ASSERT_EQ(a.grains.particles.size(), carved.grains.particles.size());
  for (std::size_t i = 0; i < a.grains.particles.size(); ++i) {
    EXPECT_EQ(a.grains.particles.x[i], carved.grains.particles.x[i]);
    EXPECT_NEAR(a.grains.particles.z[i], carved.grains.particles.z[i], 1e-15);
  }
  EXPECT_NEAR(a.inner_radius_m, carved.inner_radius_m, 1e-15);
  EXPECT_NEAR(a.height_m, carved.height_m, 1e-15);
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
