#include "core/domain.hpp"

#include <cmath>

namespace soilunit {

double Domain::width(int axis) const {
  const Vec3 a = cell_m.col((axis + 1) % 3);
  const Vec3 b = cell_m.col((axis + 2) % 3);
  return volume_m3() / a.cross(b).norm();
}

}  // namespace soilunit
