// The stepper: composes the stages below it (neighbor search, forces,
// integration) over an immutable compiled model (model/model.hpp) and the
// mutable state (model/state.hpp), advanced by velocity Verlet
// (docs/physics.md §3).
//
// One step is a fixed sequence of stages:
//   half kick -> drift (+ affine cell flow, wall motion) -> neighbor rebuild
//   if anything moved more than the skin allows -> forces (pairs, then walls)
//   -> half kick -> non-finite check.
// Forces are bit-identical whatever the thread count: see forces.cpp.
#pragma once

#include <cstdint>
#include <functional>

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

class Simulation {
 public:
  /// Compiles the model against the state (model/compile.hpp: throws
  /// InputError naming the key and allowed range), builds the first neighbor
  /// list and computes the initial forces.
  Simulation(SimModel model, SimState state, KernelOptions kernel = {});

  void step();
  void run(std::uint64_t steps);

  /// Called at the start of every step, before the first half kick: the place
  /// for servos that steer walls or the cell (later tests use it).
  void set_step_hook(std::function<void(Simulation&)> hook) { hook_ = std::move(hook); }

  const CompiledModel& model() const { return model_; }
  /// Switches the pair kernel's width mid-run (KernelOptions::max_lanes):
  /// the same bits at any width, so benchmarks can interleave two widths
  /// in one run and compare them on the same bed at the same moment.
  void set_kernel_max_lanes(int lanes) { kernel_.max_lanes = lanes; }
  const SimState& state() const { return state_; }
  SimState& mutable_state() { return state_; }
  /// Moves the state out, e.g. to continue it under another model (the
  /// packing stage hands its specimen to the test stage). The simulation is
  /// unusable afterwards.
  SimState take_state() && { return std::move(state_); }
  double dt_s() const { return model_.dt_s; }

  /// Recomputes the neighbor list now (after external changes to positions).
  void rebuild_neighbors();

 private:
  void compute_forces();
  bool needs_rebuild() const;
  [[noreturn]] void report_non_finite() const;  ///< throws SimulationError naming the particle

  KernelOptions kernel_;
  SimState state_;
  CompiledModel model_;
  std::function<void(Simulation&)> hook_;
};

}  // namespace soilunit
