#include "assembly/geostatic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "lab/deposition.hpp"

namespace soilunit::assembly {

std::vector<Mat3> particle_stress_moments_Nm(const SimState& s) {
  if (!s.record_pair_forces) throw std::logic_error("particle_stress_moments_Nm needs SimState::record_pair_forces");
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  std::vector<Mat3> m(p.size(), Mat3::Zero());
  std::array<Vec3, 27> shift;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) shift[(a + 1) * 9 + (b + 1) * 3 + (c + 1)] = s.domain.cell_m * Vec3(a, b, c);
  for (std::size_t k = 0; k < pc.size(); ++k) {
    if (pc.touching[k] == 0) continue;
    const Index i = pc.i[k], j = pc.j[k];
    const Vec3 l = p.position(j) - p.position(i) + shift[pc.image[k]];
    const double distance = l.norm();
    if (!(distance > 0)) continue;
    const Vec3 n = l / distance;
    const double half_overlap = 0.5 * (p.radius_m[i] + p.radius_m[j] - distance);
    const Vec3 f = pc.load[k].force();  // on j; -f on i
    m[i] += f * n.transpose() * (p.radius_m[i] - half_overlap);
    m[j] += f * n.transpose() * (p.radius_m[j] - half_overlap);
  }
  const WallContacts& w = s.wall_contacts;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (w.touching[k] == 0) continue;
    const Index i = w.particle[k];
    const Vec3 f(w.force_x[k], w.force_y[k], w.force_z[k]);
    const Vec3 branch = Vec3(w.contact_x[k], w.contact_y[k], w.contact_z[k]) - p.position(i);
    m[i] -= f * branch.transpose();
  }
  for (Mat3& moment : m) moment = 0.5 * (moment + moment.transpose()).eval();
  return m;
}

bool Rev::contains(const Vec3& p) const {
  if (!cylinder) return box.contains(p);
  return p.z() >= box.lo_m.z() && p.z() < box.hi_m.z() &&
         std::hypot(p.x() - centre_x_m, p.y() - centre_y_m) < radius_m;
}

double Rev::volume_m3(const Container& c) const {
  if (cylinder) return kPi * radius_m * radius_m * (box.hi_m.z() - box.lo_m.z());
  return volume_inside_m3(box, c);
}

std::vector<Rev> axis_revs(double radius_m, double height_m, double surface_height_m) {
  std::vector<Rev> out;
  for (int k = 0; (k + 1) * height_m <= surface_height_m; ++k) {
    Rev r;
    r.name = "REV_" + std::to_string(k + 1);
    r.radius_m = radius_m;
    r.box.lo_m = Vec3(-radius_m, -radius_m, k * height_m);
    r.box.hi_m = Vec3(radius_m, radius_m, (k + 1) * height_m);
    out.push_back(r);
  }
  return out;
}

std::vector<Rev> grid_revs(const Container& c, const std::array<int, 3>& cells, double surface_height_m) {
  std::vector<Rev> out;
  const Vec3 lo(-c.half_x_m(), -c.half_y_m(), 0.0), hi(c.half_x_m(), c.half_y_m(), surface_height_m);
  const Vec3 size = (hi - lo).cwiseQuotient(Vec3(cells[0], cells[1], cells[2]));
  for (int kz = 0; kz < cells[2]; ++kz)
    for (int ky = 0; ky < cells[1]; ++ky)
      for (int kx = 0; kx < cells[0]; ++kx) {
        Rev r;
        r.cylinder = false;
        r.name = "cell_" + std::to_string(kx) + "_" + std::to_string(ky) + "_" + std::to_string(kz);
        r.box.lo_m = lo + size.cwiseProduct(Vec3(kx, ky, kz));
        r.box.hi_m = lo + size.cwiseProduct(Vec3(kx + 1, ky + 1, kz + 1));
        out.push_back(r);
      }
  return out;
}

Overburden::Overburden(const SimState& s, double gravity_m_s2, double footprint_area_m2) : area_m2_(footprint_area_m2) {
  const ParticleArrays& p = s.particles;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.z[a] < p.z[b]; });
  z_.resize(p.size());
  weight_.assign(p.size() + 1, 0.0);
  for (std::size_t k = 0; k < order.size(); ++k) z_[k] = p.z[order[k]];
  for (std::size_t k = order.size(); k-- > 0;) weight_[k] = weight_[k + 1] + p.mass_kg[order[k]] * gravity_m_s2;
}

double Overburden::above_Pa(double z_m) const {
  const std::size_t k = std::size_t(std::upper_bound(z_.begin(), z_.end(), z_m) - z_.begin());
  return weight_[k] / area_m2_;
}

std::vector<RevStress> rev_stresses(const std::vector<Rev>& revs, const SimState& s, const std::vector<Mat3>& moments,
                                    const Container& c) {
  const ParticleArrays& p = s.particles;
  std::vector<RevStress> out;
  for (const Rev& rev : revs) {
    RevStress r;
    r.rev = rev;
    double solid = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!rev.contains(p.position(Index(i)))) continue;
      r.stress_Pa += moments[i];
      solid += 4.0 / 3.0 * kPi * std::pow(p.radius_m[i], 3);
      ++r.particles;
    }
    const double v = rev.volume_m3(c);
    if (v > 0) r.stress_Pa /= v, r.solid_fraction = solid / v;
    out.push_back(r);
  }
  return out;
}

namespace {

lab::Footprint footprint_of(const Container& c) {
  return {c.half_x_m(), c.half_y_m(), c.shape == ContainerShape::kCylinder, c.shape != ContainerShape::kPeriodicBox};
}

}  // namespace

BulkVolumes bulk_volumes(const SimState& s, const Container& c) {
  BulkVolumes b;
  b.surface_height_m = lab::surface_height_m(s, footprint_of(c));
  b.total_m3 = c.footprint_area_m2() * b.surface_height_m;
  for (double r : s.particles.radius_m) b.solid_m3 += 4.0 / 3.0 * kPi * r * r * r;
  b.void_m3 = b.total_m3 - b.solid_m3;
  b.porosity = b.total_m3 > 0 ? b.void_m3 / b.total_m3 : 0.0;
  return b;
}

RegionPorosity region_porosity(const SimState& s, const std::vector<std::uint16_t>& region_of_species,
                               std::uint16_t region, const RegionBox& box, const Container& c) {
  const ParticleArrays& p = s.particles;
  RegionPorosity out;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, diameters = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (region_of_species[p.species[i]] != region) continue;
    lo = std::min(lo, p.z[i]), hi = std::max(hi, p.z[i]);
    diameters += 2 * p.radius_m[i];
    ++out.particles;
  }
  if (out.particles == 0) return out;
  const double d = diameters / double(out.particles);
  out.z_lo_m = lo + d, out.z_hi_m = hi - d;
  if (!(out.z_hi_m > out.z_lo_m)) out.z_lo_m = lo, out.z_hi_m = hi;  // a layer too thin for a core
  RegionBox slab = box;
  slab.lo_m.z() = 0, slab.hi_m.z() = c.height_m;
  const double area = volume_inside_m3(slab, c) / c.height_m;
  double solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (region_of_species[p.species[i]] == region)
      solid += lab::sphere_volume_in_slab_m3(p.z[i], p.radius_m[i], out.z_lo_m, out.z_hi_m);
  const double total = area * (out.z_hi_m - out.z_lo_m);
  out.porosity = total > 0 ? 1.0 - solid / total : 0.0;
  return out;
}

}  // namespace soilunit::assembly
