#include "assembly/region_fill.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace soilunit::assembly {

Vec3 tiling_origin_m(const Container& c) { return Vec3(-c.half_x_m(), -c.half_y_m(), 0.0); }

void tile_region(const SimState& specimen, const Vec3& origin_m, const RegionBox& box, const Container& container,
                 std::uint16_t species_offset, std::uint16_t region, std::vector<PlacedSphere>& out) {
  const Domain& d = specimen.domain;
  if (!(d.periodic[0] && d.periodic[1] && d.periodic[2]))
    throw std::invalid_argument("a region is tiled from a specimen periodic along x, y and z");
  const Mat3 h = d.cell_m, h_inv = d.cell_m.inverse();
  const ParticleArrays& p = specimen.particles;
  // Each sphere's fractional position in [0, 1)^3 of its cell.
  std::vector<Vec3> fractional(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 s = h_inv * (p.position(Index(i)) - d.origin_m);
    for (int a = 0; a < 3; ++a) s[a] -= std::floor(s[a]);
    fractional[i] = s;
  }
  // The copies n (integer) with cell origin + H (n + [0,1)^3) meeting the
  // box: the range of H^-1 (corner - origin) over its corners, widened by one.
  Vec3 n_lo = Vec3::Constant(std::numeric_limits<double>::infinity()), n_hi = -n_lo;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c((corner & 1) ? box.hi_m.x() : box.lo_m.x(), (corner & 2) ? box.hi_m.y() : box.lo_m.y(),
                 (corner & 4) ? box.hi_m.z() : box.lo_m.z());
    const Vec3 f = h_inv * (c - origin_m);
    n_lo = n_lo.cwiseMin(f), n_hi = n_hi.cwiseMax(f);
  }
  const int a0 = int(std::floor(n_lo.x())) - 1, a1 = int(std::ceil(n_hi.x()));
  const int b0 = int(std::floor(n_lo.y())) - 1, b1 = int(std::ceil(n_hi.y()));
  const int c0 = int(std::floor(n_lo.z())) - 1, c1 = int(std::ceil(n_hi.z()));
  for (int c = c0; c <= c1; ++c)
    for (int b = b0; b <= b1; ++b)
      for (int a = a0; a <= a1; ++a)
        for (std::size_t i = 0; i < p.size(); ++i) {
          const Vec3 x = origin_m + h * (fractional[i] + Vec3(a, b, c));
          if (!box.contains(x) || !sphere_inside(container, x, p.radius_m[i])) continue;
          out.push_back({x, p.radius_m[i], std::uint16_t(species_offset + p.species[i]), region});
        }
}

std::size_t drop_seam_overlaps(std::vector<PlacedSphere>& spheres, const Container& container,
                               double allowed_overlap_m) {
  if (spheres.empty()) return 0;
  double largest = 0;
  Vec3 lo = spheres[0].centre_m, hi = lo;
  for (const PlacedSphere& s : spheres) {
    largest = std::max(largest, s.radius_m);
    lo = lo.cwiseMin(s.centre_m), hi = hi.cwiseMax(s.centre_m);
  }
  const bool periodic = container.shape == ContainerShape::kPeriodicBox;
  const Vec3 period(container.size_x_m, container.size_y_m, 0.0);
  if (periodic) {
    lo.x() = -container.size_x_m / 2, hi.x() = container.size_x_m / 2;
    lo.y() = -container.size_y_m / 2, hi.y() = container.size_y_m / 2;
  }
  // A uniform grid of cells at least one largest diameter wide: two touching
  // spheres sit in the same or neighbouring cells.
  const double cell = 2 * largest;
  std::array<long, 3> cells;
  for (int k = 0; k < 3; ++k) cells[k] = std::max(1L, long((hi[k] - lo[k]) / cell));
  auto cell_of = [&](const Vec3& x, int k) {
    return std::clamp(long((x[k] - lo[k]) / (hi[k] - lo[k] + 1e-300) * cells[k]), 0L, cells[k] - 1);
  };
  auto flat = [&](long a, long b, long c) { return std::size_t((c * cells[1] + b) * cells[0] + a); };
  std::vector<std::uint32_t> count(std::size_t(cells[0] * cells[1] * cells[2]) + 1, 0);
  std::vector<std::size_t> cell_index(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Vec3& x = spheres[i].centre_m;
    cell_index[i] = flat(cell_of(x, 0), cell_of(x, 1), cell_of(x, 2));
    ++count[cell_index[i] + 1];
  }
  for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  std::vector<std::uint32_t> members(spheres.size());
  {
    std::vector<std::uint32_t> next(count.begin(), count.end() - 1);
    for (std::size_t i = 0; i < spheres.size(); ++i) members[next[cell_index[i]]++] = std::uint32_t(i);
  }
  std::vector<std::uint8_t> dropped(spheres.size(), 0);
  for (std::size_t j = 0; j < spheres.size(); ++j) {
    const PlacedSphere& sj = spheres[j];
    const long ca = cell_of(sj.centre_m, 0), cb = cell_of(sj.centre_m, 1), cc = cell_of(sj.centre_m, 2);
    bool overlaps = false;
    for (long dc = -1; dc <= 1 && !overlaps; ++dc)
      for (long db = -1; db <= 1 && !overlaps; ++db)
        for (long da = -1; da <= 1 && !overlaps; ++da) {
          long a = ca + da, b = cb + db;
          const long c = cc + dc;
          if (c < 0 || c >= cells[2]) continue;
          if (periodic) {
            a = (a + cells[0]) % cells[0], b = (b + cells[1]) % cells[1];
          } else if (a < 0 || a >= cells[0] || b < 0 || b >= cells[1]) {
            continue;
          }
          const std::size_t f = flat(a, b, c);
          for (std::uint32_t m = count[f]; m < count[f + 1]; ++m) {
            const std::size_t i = members[m];
            if (i >= j || dropped[i]) continue;
            Vec3 l = sj.centre_m - spheres[i].centre_m;
            bool across_seam = false;
            if (periodic)
              for (int k = 0; k < 2; ++k) {
                const double wrapped = l[k] - period[k] * std::round(l[k] / period[k]);
                across_seam = across_seam || wrapped != l[k];
                l[k] = wrapped;
              }
            if (spheres[i].region == sj.region && !across_seam) continue;
            if (spheres[i].radius_m + sj.radius_m - l.norm() > allowed_overlap_m) {
              overlaps = true;
              break;
            }
          }
        }
    dropped[j] = overlaps;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (!dropped[i]) spheres[kept++] = spheres[i];
  const std::size_t removed = spheres.size() - kept;
  spheres.resize(kept);
  return removed;
}

double largest_overlap_m(const SimState& s) {
  const ParticleArrays& p = s.particles;
  const PairContacts& pc = s.pairs;
  double deepest = 0;
  for (std::size_t k = 0; k < pc.size(); ++k) {
    const std::uint8_t code = pc.image[k];
    const Vec3 shift = s.domain.cell_m * Vec3(code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1);
    const Vec3 l = p.position(pc.j[k]) - p.position(pc.i[k]) + shift;
    deepest = std::max(deepest, p.radius_m[pc.i[k]] + p.radius_m[pc.j[k]] - l.norm());
  }
  return deepest;
}

double expected_tiled_spheres(const SimState& specimen, const RegionBox& box, const Container& container) {
  return double(specimen.particles.size()) / specimen.domain.volume_m3() * volume_inside_m3(box, container);
}

}  // namespace soilunit::assembly
