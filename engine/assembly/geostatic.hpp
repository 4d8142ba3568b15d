// Geostatic stresses of a settled body (report Sec. 4.3, Figs. 4.3.1.3-5):
// volume-averaged stress tensors over representative elementary volumes,
// porosity per region and of the whole body (Table 4.3.1.2).
//
// The stress of a volume V at rest is the Love–Weber sum over the particles
// whose centre lies in V: sigma = (1/V) sum_i M_i, with each particle's
// moment M_i = -sum_c f_ic (x) (x_c - x_i) over its contacts, walls
// included (f_ic the force on i, x_c the contact point). Summed over a whole
// body resting on the floor z = 0 the moments obey an exact identity: with
// every particle in equilibrium, sum_i M_i,zz = g sum_i m_i z_i (pair terms
// cancel at their common contact point; the floor's contact points have
// z = 0) where no side wall touches it: in a box periodic in x and y.
// tests/assembly checks the measurement against it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "assembly/container.hpp"
#include "model/state.hpp"

namespace soilunit::assembly {

/// M_i for every particle, symmetrised, compression positive [N m]. Needs
/// SimState::record_pair_forces (std::logic_error otherwise): the forces of
/// the last force stage. Pair contact points lie on the line of centres,
/// each sphere's radius less half the overlap from its centre.
std::vector<Mat3> particle_stress_moments_Nm(const SimState& state);

/// A representative elementary volume: a vertical cylinder (the report's
/// REVs, 0.1 m across and 0.2 m long on the axis) or a box (a grid cell).
struct Rev {
  std::string name;
  bool cylinder = true;
  double centre_x_m = 0, centre_y_m = 0, radius_m = 0.05;  ///< cylinder
  RegionBox box;  ///< the box; a cylinder's z range in box.lo_m.z() .. box.hi_m.z()

  bool contains(const Vec3& p) const;
  /// Volume inside the container [m^3] (a cylinder REV must lie inside it).
  double volume_m3(const Container& container) const;
  double centre_z_m() const { return 0.5 * (box.lo_m.z() + box.hi_m.z()); }
};

/// The REVs of the report: cylinders of radius_m and height_m on the axis,
/// end to end from the floor up, as many as fit below the surface.
std::vector<Rev> axis_revs(double radius_m, double height_m, double surface_height_m);
/// Box REVs: a grid of cells[0] x cells[1] x cells[2] over the container's
/// footprint (its bounding box) from the floor to the surface.
std::vector<Rev> grid_revs(const Container& container, const std::array<int, 3>& cells, double surface_height_m);

/// The overburden: the weight of the particles above a height, per unit of
/// the container's cross-section [Pa]. In a periodic box at rest it is the
/// vertical stress there exactly (no wall carries any of it); walls with
/// friction carry part of it (Janssen).
class Overburden {
 public:
  Overburden(const SimState& state, double gravity_m_s2, double footprint_area_m2);
  double above_Pa(double z_m) const;

 private:
  std::vector<double> z_;       ///< sorted centre heights
  std::vector<double> weight_;  ///< weight_[k]: total weight of particles k.. [N]
  double area_m2_ = 1;
};

struct RevStress {
  Rev rev;
  Mat3 stress_Pa = Mat3::Zero();  ///< compression positive
  std::size_t particles = 0;      ///< centres inside
  double solid_fraction = 0;      ///< solid volume of those particles / V (centre-based)
  double sigma_v_Pa() const { return stress_Pa(2, 2); }
  /// Mean horizontal stress (sigma_xx + sigma_yy) / 2 [Pa].
  double sigma_h_Pa() const { return 0.5 * (stress_Pa(0, 0) + stress_Pa(1, 1)); }
  /// K0 = sigma_h / sigma_v (NaN where sigma_v is not compressive: no ratio to report).
  double k0() const { return sigma_v_Pa() > 0 ? sigma_h_Pa() / sigma_v_Pa() : std::nan(""); }
};

/// Each REV's stress from the moments (particle_stress_moments_Nm).
std::vector<RevStress> rev_stresses(const std::vector<Rev>& revs, const SimState& state,
                                    const std::vector<Mat3>& moments_Nm, const Container& container);

/// The whole body's volumetric figures (the columns of Table 4.3.1.2).
struct BulkVolumes {
  double surface_height_m = 0;  ///< H_s: the levelled free surface (lab/deposition.hpp)
  double total_m3 = 0;          ///< footprint area x H_s
  double solid_m3 = 0;
  double void_m3 = 0;
  double porosity = 0;          ///< V_void / V_total
};
BulkVolumes bulk_volumes(const SimState& state, const Container& container);

/// Porosity of one region's own packing, away from its boundaries: in the
/// slab from one mean diameter above its lowest sphere centre to one below
/// its highest, over the region's footprint inside the container, the
/// volume of its spheres cut exactly by the slab's planes.
struct RegionPorosity {
  double porosity = 0;
  double z_lo_m = 0, z_hi_m = 0;  ///< the slab
  std::size_t particles = 0;
};
RegionPorosity region_porosity(const SimState& state, const std::vector<std::uint16_t>& region_of_species,
                               std::uint16_t region, const RegionBox& box, const Container& container);

}  // namespace soilunit::assembly
