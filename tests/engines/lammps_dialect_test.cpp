// The lammps dialect against LAMMPS itself (docs/physics.md §8): each scene
// is run by soilunit (a scene file in the dialect, read by the product's own
// reader) and by Debian's `lmp` (pair granular with the same sub-models and
// parameters, fix nve/sphere), and the whole trajectory is compared step by
// step: positions, velocities, angular velocities, forces and torques of
// every free sphere.
//
// Tolerance: 1e-6 of each quantity's largest magnitude over the run (for
// positions, of the largest displacement). Both engines do the same
// arithmetic in another order, so they differ by rounding, about 1e-15
// relative per step; over a few thousand steps of a non-chaotic two- or
// three-sphere contact that stays below 1e-9. A wrong lever arm, sign,
// damping scale or cap gives differences of order 1 (each test below was
// seen to fail when its sub-model was changed; see docs/validation.md).
// LAMMPS prints 17 significant digits (dump_modify format float %.17g).
//
// Label `engines`: needs `lmp` (scripts/setup.sh installs Debian's lammps).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/scene_config.hpp"
#include "step/simulation.hpp"

namespace soilunit {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Sphere {
  std::array<double, 3> x, v, w;
  double radius_m;
  bool fixed = false;
};

/// One contact scene in both engines' terms.
struct ContactScene {
  std::string name;
  std::vector<Sphere> spheres;
  std::string normal = "hooke", damping = "mass_velocity", tangential = "linear_history", rolling = "none";
  bool limit_damping = false;
  std::vector<double> normal_p{1e4, 0.0}, tangential_p, rolling_p;
  std::array<double, 3> gravity{0, 0, 0};
  double dt_s = 1e-6;
  int steps = 3000;
  double density_kg_m3 = 2650;
};

/// Per step, per sphere id: x, v, w, f, t (15 numbers).
using Trajectory = std::vector<std::map<int, std::array<double, 15>>>;

json scene_json(const ContactScene& c) {
  json pair = {{"species", {"grain", "grain"}}};
  const char* normal_keys[2] = {c.normal == "hertz" ? "kn_Pa" : "kn_N_m", "eta_n0"};
  for (std::size_t k = 0; k < c.normal_p.size(); ++k) pair[normal_keys[k]] = c.normal_p[k];
  const std::vector<const char*> tangential_keys =
      c.tangential == "linear_history" ? std::vector<const char*>{"kt_N_m", "xgammat", "mu_s"}
                                       : std::vector<const char*>{"xgammat", "mu_s"};
  for (std::size_t k = 0; k < c.tangential_p.size(); ++k) pair[tangential_keys[k]] = c.tangential_p[k];
  const char* rolling_keys[3] = {"k_roll_N_m", "gamma_roll_N_s_m", "mu_roll"};
  for (std::size_t k = 0; k < c.rolling_p.size(); ++k) pair[rolling_keys[k]] = c.rolling_p[k];
  json list = json::array();
  for (const Sphere& s : c.spheres)
    list.push_back({{"position_m", s.x}, {"radius_m", s.radius_m}, {"velocity_m_s", s.v},
                    {"angular_velocity_rad_s", s.w}, {"fixed", s.fixed}});
  return {{"species", {{{"name", "grain"}, {"density_kg_m3", c.density_kg_m3}}}},
          {"pairs", {pair}},
          {"contact_law",
           {{"dialect", "lammps"}, {"normal", c.normal}, {"damping", c.damping}, {"tangential", c.tangential},
            {"rolling", c.rolling}, {"limit_damping", c.limit_damping}}},
          {"domain", {{"origin_m", {-0.1, -0.1, -0.1}}, {"size_m", {0.2, 0.2, 0.2}}, {"periodic", {false, false, false}}}},
          {"particles", {{{"list", list}}}},
          {"gravity_m_s2", c.gravity},
          {"time_step_s", c.dt_s},
          {"steps", c.steps}};
}

/// soilunit's run: the state after every step (step 0: after the constructor).
Trajectory run_soilunit(const ContactScene& c) {
  Scene scene = parse_scene(scene_json(c).dump(), c.name + ".json", ".");
  Simulation sim(scene.model, scene.state);
  Trajectory out;
  auto record = [&] {
    const ParticleArrays& p = sim.state().particles;
    std::map<int, std::array<double, 15>> at;
    // LAMMPS's f includes fix gravity's m g; soilunit's integrator adds gravity itself.
    const std::array<double, 3>& g = c.gravity;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = p.mass_kg[i];
      at[int(p.id[i]) + 1] = {p.x[i],  p.y[i],  p.z[i],  p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i],
                              p.wz[i], p.fx[i] + m * g[0], p.fy[i] + m * g[1], p.fz[i] + m * g[2],
                              p.tx[i], p.ty[i], p.tz[i]};
    }
    out.push_back(at);
  };
  record();
  for (int k = 0; k < c.steps; ++k) {
    sim.step();
    record();
  }
  return out;
}

std::string lammps_deck(const ContactScene& c) {
  std::ostringstream d;
  d.precision(17);
  d << "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
    << "region box block -0.1 0.1 -0.1 0.1 -0.1 0.1 units box\ncreate_box 1 box\n";
  for (const Sphere& s : c.spheres) d << "create_atoms 1 single " << s.x[0] << " " << s.x[1] << " " << s.x[2] << " units box\n";
  for (std::size_t k = 0; k < c.spheres.size(); ++k) {
    const Sphere& s = c.spheres[k];
    d << "set atom " << k + 1 << " diameter " << 2 * s.radius_m << "\n"
      << "set atom " << k + 1 << " density " << c.density_kg_m3 << "\n"
      << "set atom " << k + 1 << " vx " << s.v[0] << " vy " << s.v[1] << " vz " << s.v[2] << "\n"
      << "set atom " << k + 1 << " omega " << s.w[0] << " " << s.w[1] << " " << s.w[2] << "\n";
  }
  d << "pair_style granular\npair_coeff * * " << c.normal;
  for (double p : c.normal_p) d << " " << p;
  d << " damping " << c.damping << " tangential " << c.tangential;
  for (double p : c.tangential_p) d << " " << p;
  if (c.rolling != "none") {
    d << " rolling " << c.rolling;
    for (double p : c.rolling_p) d << " " << p;
  }
  if (c.limit_damping) d << " limit_damping";
  d << "\nneighbor 0.002 bin\nneigh_modify delay 0 every 1 check no\n";
  std::string fixed_ids;
  for (std::size_t k = 0; k < c.spheres.size(); ++k)
    if (c.spheres[k].fixed) fixed_ids += " " + std::to_string(k + 1);
  d << "fix move all nve/sphere\n";
  const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] + c.gravity[2] * c.gravity[2]);
  if (g > 0)
    d << "fix fall all gravity " << g << " vector " << c.gravity[0] / g << " " << c.gravity[1] / g << " "
      << c.gravity[2] / g << "\n";
  // After gravity: fixes apply their forces in the order they are defined,
  // and freeze must zero what gravity adds.
  if (!fixed_ids.empty()) d << "group frozen id" << fixed_ids << "\nfix freeze frozen freeze\n";
  d << "timestep " << c.dt_s << "\n"
    << "dump out all custom 1 traj.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n"
    << "dump_modify out sort id format float %.17g\nthermo 100000\nrun " << c.steps << "\n";
  return d.str();
}

/// LAMMPS's run, read back from its dump; empty (with a failure) if it did not run.
Trajectory run_lammps(const ContactScene& c) {
  const fs::path dir = fs::temp_directory_path() / ("soilunit_lammps_" + c.name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "in.deck") << lammps_deck(c);
  const std::string command = "cd '" + dir.string() + "' && lmp -in in.deck -log log.lammps -echo none -screen none";
  const int status = std::system(command.c_str());
  Trajectory out;
  if (status != 0) {
    std::ifstream log(dir / "log.lammps");
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;
    ADD_FAILURE() << "lmp failed (exit " << status << ") on " << (dir / "in.deck") << ": " << last
                  << " (scripts/setup.sh installs Debian's lammps)";
    return out;
  }
  std::ifstream dump(dir / "traj.dump");
  std::string line;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(dump, line);
      const int n = std::stoi(line);
      while (std::getline(dump, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
      }
      std::map<int, std::array<double, 15>> at;
      for (int k = 0; k < n; ++k) {
        std::getline(dump, line);
        std::istringstream row(line);
        int id;
        row >> id;
        std::array<double, 15> q;
        for (double& x : q) row >> x;
        at[id] = q;
      }
      out.push_back(at);
    }
  }
  if (!std::getenv("SOILUNIT_KEEP_DECKS")) fs::remove_all(dir);
  return out;
}

/// Compares the free spheres' trajectories quantity by quantity (x, v, w, f, t).
void expect_same_trajectory(const ContactScene& c, double tolerance) {
  const Trajectory ours = run_soilunit(c);
  const Trajectory theirs = run_lammps(c);
  ASSERT_EQ(theirs.size(), ours.size()) << "LAMMPS dumped " << theirs.size() << " steps, soilunit ran " << ours.size();
  double largest_force = 0;
  for (const auto& step : theirs)
    for (const auto& [id, v] : step) largest_force = std::max({largest_force, std::abs(v[9]), std::abs(v[10]), std::abs(v[11])});
  ASSERT_GT(largest_force, 0) << c.name << ": the spheres never touch; the scene tests nothing";
  const char* names[5] = {"position", "velocity", "angular velocity", "force", "torque"};
  for (int q = 0; q < 5; ++q) {
    double scale = 0;  // largest magnitude of the quantity (positions: displacement) over the run
    for (const auto& step : theirs)
      for (const auto& [id, v] : step) {
        if (c.spheres[std::size_t(id - 1)].fixed) continue;
        for (int a = 0; a < 3; ++a) {
          const double origin = q == 0 ? theirs.front().at(id)[std::size_t(a)] : 0.0;
          scale = std::max(scale, std::abs(v[std::size_t(3 * q + a)] - origin));
        }
      }
    // A quantity that stays zero in LAMMPS (a head-on impact does not spin)
    // must stay exactly zero here too.
    const double unit = scale > 0 ? scale : 1.0;
    double worst = 0;
    std::size_t worst_step = 0;
    for (std::size_t s = 0; s < ours.size(); ++s)
      for (const auto& [id, v] : theirs[s]) {
        if (c.spheres[std::size_t(id - 1)].fixed) continue;
        for (int a = 0; a < 3; ++a) {
          const double d = std::abs(ours[s].at(id)[std::size_t(3 * q + a)] - v[std::size_t(3 * q + a)]) / unit;
          if (d > worst) worst = d, worst_step = s;
        }
      }
    if (std::getenv("SOILUNIT_TEST_VERBOSE") && worst > tolerance)
      for (std::size_t s = worst_step > 3 ? worst_step - 3 : 0; s <= worst_step; ++s)
        for (const auto& [id, v] : theirs[s])
          for (int a = 0; a < 3; ++a)
            std::printf("step %zu id %d %s[%d]: lammps %.17g soilunit %.17g\n", s, id, names[q], a,
                        v[std::size_t(3 * q + a)], ours[s].at(id)[std::size_t(3 * q + a)]);
    if (std::getenv("SOILUNIT_TEST_VERBOSE"))
      std::printf("  [measured] %s %s: largest difference %.3g of %.6g\n", c.name.c_str(), names[q], worst, scale);
    EXPECT_LE(worst, tolerance) << c.name << ": " << names[q] << " differs from LAMMPS by " << worst
                                << " of its largest magnitude (" << scale << ") at step " << worst_step;
  }
}

constexpr double kTolerance = 1e-6;
constexpr double kR = 0.005;  // 5 mm spheres: m = 1.39 g, contact time ~0.8 ms at k_n 1e4 N/m

ContactScene head_on() {
  ContactScene c;
  c.name = "head_on";
  c.spheres = {{{-0.00505, 0, 0}, {0.1, 0, 0}, {0, 0, 0}, kR}, {{0.00505, 0, 0}, {-0.1, 0, 0}, {0, 0, 0}, kR}};
  c.normal_p = {1e4, 20.0};  // mass_velocity: eta_n = 20 m_eff
  c.tangential_p = {2857.0, 0.5, 0.4};
  c.steps = 2500;
  return c;
}

ContactScene oblique_with_spin() {
  ContactScene c;
  c.name = "oblique_with_spin";
  c.spheres = {{{-0.0040, -0.002, 0.001}, {0.2, 0.05, 0}, {10, -40, 25}, kR},
               {{0.0040, 0.002, -0.001}, {-0.2, 0, 0.02}, {-5, 0, 60}, 0.8 * kR}};
  c.normal_p = {1e4, 20.0};
  c.tangential_p = {2857.0, 0.5, 0.3};
  c.rolling = "sds";
  c.rolling_p = {1500.0, 0.01, 0.05};
  c.steps = 3000;
  return c;
}

TEST(LammpsDialect, HeadOnHookeMassVelocity) { expect_same_trajectory(head_on(), kTolerance); }

TEST(LammpsDialect, HeadOnVelocityDampingLimited) {
  ContactScene c = head_on();
  c.name = "head_on_velocity_limited";
  c.damping = "velocity";
  c.normal_p = {1e4, 2.0};  // N s/m, 0.38 of critical: unclamped, the force would pull as they part
  c.limit_damping = true;
  expect_same_trajectory(c, kTolerance);
}

TEST(LammpsDialect, HeadOnTsujiRestitution) {
  ContactScene c = head_on();
  c.name = "head_on_tsuji";
  c.damping = "tsuji";
  c.normal_p = {1e4, 0.5};  // tsuji reads eta_n0 as the restitution coefficient
  expect_same_trajectory(c, kTolerance);
}

TEST(LammpsDialect, ObliqueWithSpinLinearHistorySds) { expect_same_trajectory(oblique_with_spin(), kTolerance); }

TEST(LammpsDialect, ObliqueHertzViscoelastic) {
  ContactScene c = oblique_with_spin();
  c.name = "oblique_hertz";
  c.normal = "hertz";
  c.damping = "viscoelastic";
  c.normal_p = {2e6, 3e4};  // N/m^2; eta_n = 3e4 a m_eff
  expect_same_trajectory(c, kTolerance);
}

TEST(LammpsDialect, ObliqueLinearNoHistory) {
  ContactScene c = oblique_with_spin();
  c.name = "oblique_nohistory";
  c.tangential = "linear_nohistory";
  c.tangential_p = {0.5, 0.3};
  expect_same_trajectory(c, kTolerance);
}

/// A sphere dropped on a fixed one, off its axis and spinning: it lands,
/// rolls over the top under gravity against the rolling resistance, and
/// leaves. Long sliding, rolling and the caps of both.
TEST(LammpsDialect, RollingOverAFixedSphere) {
  ContactScene c;
  c.name = "rolling_over";
  c.spheres = {{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, kR, true}, {{0.0015, 0, 0.0102}, {0, 0, -0.05}, {0, 30, 0}, kR}};
  c.gravity = {0, 0, -9.81};
  c.normal_p = {1e4, 20.0};
  c.tangential_p = {2857.0, 0.5, 0.5};
  c.rolling = "sds";
  c.rolling_p = {1500.0, 0.005, 0.1};
  c.steps = 20000;
  expect_same_trajectory(c, kTolerance);
}

/// Three spheres in a row, the middle one hit from both sides at once:
/// several contacts per sphere, their forces summed.
TEST(LammpsDialect, ThreeSphereChain) {
  ContactScene c;
  c.name = "three_chain";
  c.spheres = {{{-0.0102, 0.0003, 0}, {0.15, 0, 0.01}, {0, 0, 20}, kR},
               {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, kR},
               {{0.0102, -0.0002, 0.0004}, {-0.1, 0.02, 0}, {15, 0, 0}, kR}};
  c.normal_p = {1e4, 20.0};
  c.tangential_p = {2857.0, 0.5, 0.4};
  c.rolling = "sds";
  c.rolling_p = {1500.0, 0.01, 0.05};
  c.steps = 4000;
  expect_same_trajectory(c, kTolerance);
}

}  // namespace
}  // namespace soilunit
