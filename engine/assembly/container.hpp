// The vessel of a megascopic assembly (report Sec. 4.3) and the regions it
// is divided into.
//
// Three containers, each with a flat rigid floor at z = 0 and open at the
// top: a rigid vertical cylinder about the z axis (the report's geostatic
// columns), a rigid box centred on the z axis, and a box periodic in x and y
// (a laterally infinite layer: the one geometry where the vertical stress at
// depth z is exactly the weight above per unit area, no wall carrying any of
// it). Regions are axis-aligned boxes: a horizontal layer spans the whole
// footprint; a block is one cell of a grid.
#pragma once

#include <string>
#include <vector>

#include "core/domain.hpp"
#include "core/walls.hpp"

namespace soilunit::assembly {

enum class ContainerShape { kCylinder, kBox, kPeriodicBox };
const char* container_shape_name(ContainerShape shape);  ///< "cylinder", "box", "periodic_box"

struct Container {
  ContainerShape shape = ContainerShape::kCylinder;
  double radius_m = 0.25;     ///< cylinder; the report's columns are 0.5 m across
  double size_x_m = 0.5;      ///< box edges along x and y, centred on the z axis
  double size_y_m = 0.5;
  double height_m = 0.2;      ///< height to fill: the top of the highest region [m]

  /// Area of the horizontal cross-section [m^2].
  double footprint_area_m2() const;
  /// Half-extents of the footprint's bounding box along x and y [m].
  double half_x_m() const;
  double half_y_m() const;
};

/// An axis-aligned box [lo, hi] [m].
struct RegionBox {
  Vec3 lo_m = Vec3::Zero();
  Vec3 hi_m = Vec3::Zero();

  bool contains(const Vec3& p) const;
  double volume_m3() const;
  /// The boxes share volume (touching faces do not count).
  bool overlaps(const RegionBox& other) const;
};

/// The box's volume inside the container [m^3]: exact for the boxes; for
/// the cylinder by midpoint quadrature of the chord lengths over 2,000
/// strips (relative error below 1e-6 for any box that cuts the circle).
double volume_inside_m3(const RegionBox& box, const Container& container);

/// The sphere lies wholly inside the container (periodic sides never cut).
bool sphere_inside(const Container& container, const Vec3& centre_m, double radius_m);

/// The container's rigid walls for a model, made of `species`: the floor,
/// then the cylinder or the four side planes (none for the periodic box).
std::vector<WallSpec> container_walls(const Container& container, std::uint16_t species);

/// The simulation domain: periodic in x and y for the periodic box; else a
/// bounding box with `headroom_m` above the fill and a margin below the
/// floor (a sphere leaving it stops the run).
Domain container_domain(const Container& container, double headroom_m);

}  // namespace soilunit::assembly
