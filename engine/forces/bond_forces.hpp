// Bond and pressure-face forces (core/bonds.hpp), added after the contact
// forces. Serial loops in list order: a membrane has a few thousand bonds
// against the specimen's tens of thousands of contacts, and a fixed order
// keeps the sums bit-identical whatever the thread count.
#pragma once

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

/// Adds the bonds' spring–dashpot forces and the faces' pressure loads to
/// state.particles.f*. Needs a fresh id map (refresh_id_map).
void add_bond_and_face_forces(const SimModel& model, SimState& state);

/// Force that one bond exerts on particle b [N], for its current positions and
/// velocities (a pulls b back when stretched).
Vec3 bond_force_on_b(const Bond& bond, const Vec3& xa_m, const Vec3& xb_m, const Vec3& va_m_s, const Vec3& vb_m_s,
                     double inv_mass_a, double inv_mass_b);

}  // namespace soilunit
