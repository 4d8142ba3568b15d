#include "step/simulation.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "forces/forces.hpp"
#include "integrate/integration.hpp"
#include "model/compile.hpp"
#include "neighbor/neighbor_list.hpp"

namespace soilunit {

Simulation::Simulation(SimModel model, SimState state, KernelOptions kernel)
    : kernel_(kernel), state_(std::move(state)), model_(compile_model(std::move(model), state_, kernel_.compiled_in)) {
  state_.walls.resize(model_.spec.walls.size());
  for (std::size_t w = 0; w < model_.spec.walls.size(); ++w) {
    WallState& ws = state_.walls[w];
    ws.point_m = model_.spec.walls[w].point_m;
    ws.radius_m = model_.spec.walls[w].radius_m;
    ws.velocity_m_s = model_.spec.walls[w].velocity_m_s;
    ws.radial_velocity_m_s = model_.spec.walls[w].radial_velocity_m_s;
  }
  rebuild_neighbor_lists(model_, state_);
  compute_forces();
}

void Simulation::rebuild_neighbors() { rebuild_neighbor_lists(model_, state_); }

bool Simulation::needs_rebuild() const { return neighbor_lists_stale(model_, state_); }

void Simulation::compute_forces() { soilunit::compute_forces(model_, kernel_, state_); }

void Simulation::report_non_finite() const {
  const ParticleArrays& p = state_.particles;
  // Report the bad particle with the smallest id so the message is reproducible.
  std::size_t worst = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool ok = std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) && std::isfinite(p.vz[i]) &&
                    std::isfinite(p.wx[i]) && std::isfinite(p.wy[i]) && std::isfinite(p.wz[i]);
    if (!ok && (worst == p.size() || p.id[i] < p.id[worst])) worst = i;
  }
  std::ostringstream msg;
  msg << "non-finite velocity of particle " << p.id[worst] << " at step " << state_.step << " (t = " << state_.time_s
      << " s, position (" << p.x[worst] << ", " << p.y[worst] << ", " << p.z[worst] << ") m); likely cause: dt = "
      << model_.dt_s << " s too large for the stiffest contact (critical " << model_.critical_time_step_s
      << " s), or a huge initial overlap";
  throw SimulationError(msg.str());
}

void Simulation::step() {
  if (hook_) hook_(*this);
  kick_drift_pack(model_, state_);
  for (std::size_t w = 0; w < model_.spec.walls.size(); ++w)
    advance_wall(model_.spec.walls[w], state_.walls[w], model_.dt_s);
  if (needs_rebuild()) rebuild_neighbor_lists(model_, state_);
  compute_forces();
  const bool bad = half_kick(model_, state_);
  state_.time_s += model_.dt_s;
  ++state_.step;
  if (bad) report_non_finite();
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) step();
}

}  // namespace soilunit
