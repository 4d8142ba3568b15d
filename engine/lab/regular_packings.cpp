#include "lab/regular_packings.hpp"

#include <cmath>
#include <vector>

namespace soilunit::lab {

double closed_form_stress_ratio(RegularPacking packing, double mu) {
  const double r2 = std::sqrt(2.0);
  return packing == RegularPacking::kRhombic ? (4 + 2 * r2 * mu) / (1 - r2 * mu) : 2 * (1 + mu) / (1 - mu);
}

SimState make_regular_packing(RegularPacking packing, const Species& material, double radius_m, const std::array<int, 3>& cells) {
  const double r = radius_m;
  Vec3 unit;
  std::vector<Vec3> basis;
  if (packing == RegularPacking::kFccCubeAxis) {
    const double a = 2 * std::sqrt(2.0) * r;
    unit = Vec3(a, a, a);
    basis = {Vec3(0, 0, 0), Vec3(a / 2, a / 2, 0), Vec3(a / 2, 0, a / 2), Vec3(0, a / 2, a / 2)};
  } else {
    const double h = 2 * std::sqrt(2.0 / 3.0) * r;  // layer spacing
    const double ay = 2 * std::sqrt(3.0) * r;
    unit = Vec3(2 * r, ay, 3 * h);
    // Each layer: a rectangular cell with two spheres; layers A, B, C are
    // shifted by (0, 0), (r, r/sqrt3), (0, 2r/sqrt3) (mod the cell).
    const Vec3 shift[3] = {Vec3(0, 0, 0), Vec3(r, r / std::sqrt(3.0), 0), Vec3(0, 2 * r / std::sqrt(3.0), 0)};
    for (int layer = 0; layer < 3; ++layer)
      for (const Vec3& in_plane : {Vec3(0, 0, 0), Vec3(r, std::sqrt(3.0) * r, 0)}) {
        Vec3 x = in_plane + shift[layer] + Vec3(0, 0, layer * h);
        if (x.x() >= 2 * r) x.x() -= 2 * r;
        if (x.y() >= ay) x.y() -= ay;
        basis.push_back(x);
      }
  }
  SimState s;
  s.domain.origin_m = Vec3::Zero();
  s.domain.cell_m = Vec3(unit.x() * cells[0], unit.y() * cells[1], unit.z() * cells[2]).asDiagonal();
  s.domain.periodic = {true, true, true};
  ParticleId id = 0;
  for (int a = 0; a < cells[0]; ++a)
    for (int b = 0; b < cells[1]; ++b)
      for (int c = 0; c < cells[2]; ++c)
        for (const Vec3& x : basis)
          s.particles.add(id++, 0, x + Vec3(a * unit.x(), b * unit.y(), c * unit.z()), r, material.density_kg_m3,
                          material.bulk_modulus_Pa(), false);
  return s;
}

}  // namespace soilunit::lab
