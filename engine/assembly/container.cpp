#include "assembly/container.hpp"

#include <algorithm>
#include <cmath>

#include "lab/deposition.hpp"

namespace soilunit::assembly {

const char* container_shape_name(ContainerShape shape) {
  switch (shape) {
    case ContainerShape::kCylinder: return "cylinder";
    case ContainerShape::kBox: return "box";
    case ContainerShape::kPeriodicBox: return "periodic_box";
  }
  return "?";
}

double Container::footprint_area_m2() const {
  return shape == ContainerShape::kCylinder ? kPi * radius_m * radius_m : size_x_m * size_y_m;
}
double Container::half_x_m() const { return shape == ContainerShape::kCylinder ? radius_m : size_x_m / 2; }
double Container::half_y_m() const { return shape == ContainerShape::kCylinder ? radius_m : size_y_m / 2; }

bool RegionBox::contains(const Vec3& p) const {
  return (p.array() >= lo_m.array()).all() && (p.array() < hi_m.array()).all();
}

double RegionBox::volume_m3() const { return (hi_m - lo_m).cwiseMax(0.0).prod(); }

bool RegionBox::overlaps(const RegionBox& o) const {
  return (lo_m.array() < o.hi_m.array()).all() && (o.lo_m.array() < hi_m.array()).all();
}

double volume_inside_m3(const RegionBox& box, const Container& c) {
  const double height = std::max(0.0, std::min(box.hi_m.z(), c.height_m) - std::max(box.lo_m.z(), 0.0));
  auto clipped = [](double lo, double hi, double a, double b) { return std::max(0.0, std::min(hi, b) - std::max(lo, a)); };
  if (c.shape != ContainerShape::kCylinder)
    return height * clipped(box.lo_m.x(), box.hi_m.x(), -c.half_x_m(), c.half_x_m()) *
           clipped(box.lo_m.y(), box.hi_m.y(), -c.half_y_m(), c.half_y_m());
  const double x0 = std::max(box.lo_m.x(), -c.radius_m), x1 = std::min(box.hi_m.x(), c.radius_m);
  if (!(x1 > x0)) return 0.0;
  constexpr int kStrips = 2000;
  const double dx = (x1 - x0) / kStrips;
  double area = 0;
  for (int k = 0; k < kStrips; ++k) {
    const double x = x0 + (k + 0.5) * dx;
    const double half_chord = std::sqrt(std::max(0.0, c.radius_m * c.radius_m - x * x));
    area += clipped(box.lo_m.y(), box.hi_m.y(), -half_chord, half_chord) * dx;
  }
  return area * height;
}

bool sphere_inside(const Container& c, const Vec3& p, double r) {
  if (p.z() - r < 0) return false;
  switch (c.shape) {
    case ContainerShape::kCylinder: return std::hypot(p.x(), p.y()) + r <= c.radius_m;
    case ContainerShape::kBox:
      return std::abs(p.x()) + r <= c.size_x_m / 2 && std::abs(p.y()) + r <= c.size_y_m / 2;
    case ContainerShape::kPeriodicBox: return true;
  }
  return false;
}

std::vector<WallSpec> container_walls(const Container& c, std::uint16_t species) {
  // The cylinder is the lab's vessel: a floor at z = 0 and the wall about the z axis.
  if (c.shape == ContainerShape::kCylinder) return lab::cylinder_container_walls({c.radius_m, c.height_m}, species);
  std::vector<WallSpec> walls;
  auto plane = [&](const char* name, const Vec3& point, const Vec3& normal) {
    WallSpec w;
    w.name = name;
    w.shape = WallShape::kPlane;
    w.point_m = point;
    w.direction = normal;
    w.species = species;
    walls.push_back(w);
  };
  plane("floor", Vec3::Zero(), Vec3::UnitZ());
  if (c.shape == ContainerShape::kBox) {
    plane("x_min", Vec3(-c.size_x_m / 2, 0, 0), Vec3::UnitX());
    plane("x_max", Vec3(c.size_x_m / 2, 0, 0), -Vec3::UnitX());
    plane("y_min", Vec3(0, -c.size_y_m / 2, 0), Vec3::UnitY());
    plane("y_max", Vec3(0, c.size_y_m / 2, 0), -Vec3::UnitY());
  }
  return walls;
}

Domain container_domain(const Container& c, double headroom_m) {
  Domain d;
  const double margin_x = c.shape == ContainerShape::kPeriodicBox ? 0.0 : 0.01 * c.half_x_m();
  const double margin_y = c.shape == ContainerShape::kPeriodicBox ? 0.0 : 0.01 * c.half_y_m();
  const double below = 0.01 * c.height_m + headroom_m;
  d.origin_m = Vec3(-c.half_x_m() - margin_x, -c.half_y_m() - margin_y, -below);
  d.cell_m = Vec3(2 * (c.half_x_m() + margin_x), 2 * (c.half_y_m() + margin_y), c.height_m + below + headroom_m)
                 .asDiagonal();
  if (c.shape == ContainerShape::kPeriodicBox) d.periodic = {true, true, false};
  return d;
}

}  // namespace soilunit::assembly
