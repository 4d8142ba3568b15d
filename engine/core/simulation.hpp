// The simulation: an immutable model (materials, contact law, walls, dt) and
// the mutable state (particles, cell, walls, contact lists), advanced by
// velocity Verlet (MODEL.md §3).
//
// One step is a fixed sequence of stages:
//   half kick -> drift (+ affine cell flow, wall motion) -> neighbor rebuild
//   if anything moved more than the skin allows -> forces (pairs, then walls)
//   -> half kick -> non-finite check.
// Forces are bit-identical whatever the thread count: see forces.cpp.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/bonds.hpp"
#include "core/domain.hpp"
#include "core/materials.hpp"
#include "core/packed_particles.hpp"
#include "core/particles.hpp"
#include "core/walls.hpp"
#include "neighbor/contact_list.hpp"

namespace soilunit {

/// Features a scene uses; the force kernel is compiled for each combination so
/// a scene pays only for what it uses ("model only what a scene needs").
struct Features {
  bool rolling = false;    ///< some pair has mu_rolling > 0
  bool capillary = false;  ///< some pair has GAMMA > 0
  bool hertz = false;      ///< Hertz–Mindlin instead of the linear law
};

/// Default fraction of the Cundall critical step (Eqn 2.4.1.4). Velocity
/// Verlet with a velocity-dependent dashpot is first-order accurate in the
/// dissipation: a sphere hitting a fixed sphere with the clamped dashpot
/// rebounds with e_N too high by about 2% (NDAMP 0.3) to 3% (NDAMP 0.7) at
/// 0.2, against 6–8% at 0.5 and 14–25% at 1.0 (`soilunit bench impact`,
/// BENCHMARKS.md); two free spheres (m_eff = m/2) see about twice that.
/// 0.2 keeps that error within the report's own scatter; quasi-static tests may
/// choose a larger factor after the speed-against-error study.
inline constexpr double kDefaultTimeStepFactor = 0.2;

struct SimModel {
  std::string source;  ///< where the model came from, for error messages (a file name)
  std::vector<Species> species;
  std::vector<PairCoefficients> pair_coefficients;  ///< species.size()^2, row-major, symmetric
  ContactLawOptions law;
  std::vector<WallSpec> walls;
  Vec3 gravity_m_s2 = Vec3::Zero();
  double time_step_s = 0.0;       ///< explicit dt; 0: time_step_factor * critical step
  double time_step_factor = kDefaultTimeStepFactor;  ///< f in dt = f dt_c, (0, 1]
  double skin_m = 0.0;            ///< Verlet skin; 0: half the smallest radius
  double local_damping = 0.0;     ///< Cundall non-viscous damping in [0, 1); reported when used
  std::vector<Bond> bonds;                  ///< bonded particle pairs (core/bonds.hpp)
  std::vector<PressureFace> pressure_faces; ///< loaded by SimState::face_pressure_Pa
  /// Benchmarks only (`soilunit bench bed --compile-in`): kernel features
  /// compiled in although the scene does not use them, to measure what the
  /// specialisation saves. Results are unchanged; only the cost moves.
  Features kernel_compiled_in;
  bool kernel_affine_compiled_in = false;
  /// Widest batched pair kernel to use where the processor has it and the
  /// scene's law is one it implements (forces/pair_batch_simd.hpp): 8 pairs
  /// per vector (AVX-512), 4 (AVX2), 1 the scalar kernel. Same bits at any
  /// width; a knob for tests and benchmarks.
  int kernel_max_lanes = 8;

  // Derived by Simulation::Simulation, read-only afterwards.
  std::vector<PairConstants> pair_table;
  Features features;
  double critical_time_step_s = 0.0;
  /// Stability limit of the explicit tangential dashpots (relations.hpp,
  /// tangential_dashpot_stable_step_s), minimum over species pairs at their
  /// smallest radii; infinite without tangential damping or under Hertz.
  double damping_time_step_s = 0.0;
  /// dt came out of time_step_factor but was lowered to damping_time_step_s.
  bool time_step_limited_by_damping = false;
  /// Stability limit of the tangential springs (relations.hpp,
  /// tangential_spring_stable_step_s), minimum over species pairs at their
  /// smallest radii; infinite under Hertz.
  double tangential_spring_time_step_s = 0.0;
  /// dt came out of time_step_factor but was lowered to tangential_spring_time_step_s.
  bool time_step_limited_by_tangential_spring = false;
  double capillary_margin_m = 0.0;  ///< largest rupture distance of any bridge
  /// Cundall step of the stiffest bonded particle, 0.2 pi sqrt(m / sum k_b)
  /// over its bonds (the form of Eqn 2.4.1.4); infinite without bonds.
  double bond_time_step_s = 0.0;
};

/// Positions and cell at the last neighbor rebuild (for the rebuild test).
struct NeighborReference {
  std::vector<double> x, y, z;
  Mat3 cell_m = Mat3::Identity();
  double largest_cutoff_m = 0.0;
};

struct SimState {
  ParticleArrays particles;
  Domain domain;
  std::vector<WallState> walls;  ///< one per model wall
  PairContacts pairs;
  WallContacts wall_contacts;
  NeighborReference reference;
  double time_s = 0.0;
  std::uint64_t step = 0;
  std::uint64_t rebuilds = 0;
  /// Keep every pair's force in pairs.force_* after each force stage (on one
  /// thread they are otherwise summed without being stored). Stress
  /// measurements (measure.hpp) need it.
  bool record_pair_forces = false;
  double face_pressure_Pa = 0.0;  ///< pressure on SimModel::pressure_faces
  IdMap ids;                      ///< for bonds and faces; refreshed after each rebuild
  PackedParticles packed;         ///< the pair kernel's inputs (packed_particles.hpp)
};

class Simulation {
 public:
  /// Validates the model against the state (throws InputError naming the
  /// key and allowed range), derives the pair table, dt and features, builds
  /// the first neighbor list and computes the initial forces.
  Simulation(SimModel model, SimState state);

  void step();
  void run(std::uint64_t steps);

  /// Called at the start of every step, before the first half kick: the place
  /// for servos that steer walls or the cell (later tests use it).
  void set_step_hook(std::function<void(Simulation&)> hook) { hook_ = std::move(hook); }

  const SimModel& model() const { return model_; }
  /// Switches the pair kernel's width mid-run (SimModel::kernel_max_lanes):
  /// the same bits at any width, so benchmarks can interleave two widths
  /// in one run and compare them on the same bed at the same moment.
  void set_kernel_max_lanes(int lanes) { model_.kernel_max_lanes = lanes; }
  const SimState& state() const { return state_; }
  SimState& mutable_state() { return state_; }
  /// Moves the state out, e.g. to continue it under another model (the
  /// packing stage hands its specimen to the test stage). The simulation is
  /// unusable afterwards.
  SimState take_state() && { return std::move(state_); }
  double dt_s() const { return dt_s_; }

  /// Recomputes the neighbor list now (after external changes to positions).
  void rebuild_neighbors();

 private:
  void compute_forces();
  bool needs_rebuild() const;
  [[noreturn]] void report_non_finite() const;  ///< throws SimulationError naming the particle

  SimModel model_;
  SimState state_;
  double dt_s_ = 0.0;
  std::function<void(Simulation&)> hook_;
};

}  // namespace soilunit
