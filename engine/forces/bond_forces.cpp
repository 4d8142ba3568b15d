#include "forces/bond_forces.hpp"

#include <cmath>

namespace soilunit {

Vec3 bond_force_on_b(const Bond& bond, const Vec3& xa, const Vec3& xb, const Vec3& va, const Vec3& vb,
                     double inv_mass_a, double inv_mass_b) {
  const Vec3 d = xb - xa;
  const double length = d.norm();
  if (!(length > 0)) return Vec3::Zero();
  if (bond.tension_only && length <= bond.rest_length_m) return Vec3::Zero();
  const Vec3 n = d / length;
  double damping = 0;
  const double inv_sum = inv_mass_a + inv_mass_b;
  if (bond.damping_ratio > 0 && inv_sum > 0)
    damping = 2 * bond.damping_ratio * std::sqrt(bond.stiffness_N_m / inv_sum);
  const double stretch_rate = (vb - va).dot(n);
  // Tension (stretched, or separating) pulls b towards a.
  return -(bond.stiffness_N_m * (length - bond.rest_length_m) + damping * stretch_rate) * n;
}

void add_bond_and_face_forces(const SimModel& model, SimState& s) {
  ParticleArrays& p = s.particles;
  const std::vector<Index>& at = s.ids.index_of_id;
  for (const Bond& bond : model.bonds) {
    const Index a = at[bond.a], b = at[bond.b];
    if (p.inv_mass_1_kg[a] == 0 && p.inv_mass_1_kg[b] == 0) continue;
    const Vec3 f = bond_force_on_b(bond, p.position(a), p.position(b), p.velocity(a), p.velocity(b),
                                   p.inv_mass_1_kg[a], p.inv_mass_1_kg[b]);
    p.fx[b] += f.x(), p.fy[b] += f.y(), p.fz[b] += f.z();
    p.fx[a] -= f.x(), p.fy[a] -= f.y(), p.fz[a] -= f.z();
  }
  if (s.face_pressure_Pa == 0) return;
  // F = -p (area vector) on the face, a third to each corner.
  const double third = -s.face_pressure_Pa / 6.0;  // area vector = cross / 2
  for (const PressureFace& face : model.pressure_faces) {
    const Index a = at[face.a], b = at[face.b], c = at[face.c];
    const Vec3 xa = p.position(a);
    const Vec3 f = third * (p.position(b) - xa).cross(p.position(c) - xa);
    for (Index q : {a, b, c}) p.fx[q] += f.x(), p.fy[q] += f.y(), p.fz[q] += f.z();
  }
}

}  // namespace soilunit
