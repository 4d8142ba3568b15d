#include "lab/membrane.hpp"

#include <array>
#include <cmath>

#include "core/error.hpp"

namespace soilunit::lab {

double bond_spring_N_m(const MembraneSpec& spec) {
  return spec.bond_stiffness_Pa_m * kPi * spec.sphere_radius_m * spec.sphere_radius_m;
}

double sheet_stiffness_N_m(const MembraneSpec& spec) { return 2.0 * bond_spring_N_m(spec) / std::sqrt(3.0); }

MembraneLayout build_membrane(const MembraneSpec& spec, std::uint16_t species, double inner_radius_m,
                              double z_bottom_m, double z_top_m, ParticleId first_id, SimModel& model,
                              SimState& state) {
  const double r = spec.sphere_radius_m;
  MembraneLayout layout;
  layout.sphere_radius_m = r;
  layout.species = species;
  layout.centre_radius_m = inner_radius_m + r;
  // Around: n spheres at least 2r apart (chord), rows at least r sqrt(3) apart.
  const int around = int(std::floor(kPi / std::asin(r / layout.centre_radius_m)));
  const double height = z_top_m - z_bottom_m;
  const int rows = int(std::floor(height / (std::sqrt(3.0) * r))) + 1;
  if (around < 6 || rows < 3)
    throw InputError("", "/triaxial/membrane/sphere_radius_m",
                     std::to_string(r) + " m is too large for a specimen of radius " + std::to_string(inner_radius_m) +
                         " m and height " + std::to_string(height) + " m (needs 6 spheres around and 3 rings)");
  const double dtheta = 2 * kPi / around;
  const double dz = height / (rows - 1);
  ParticleId next = first_id;
  for (int k = 0; k < rows; ++k) {
    const bool clamped = k == 0 || k == rows - 1;
    const double shift = (k % 2) * 0.5 * dtheta;
    std::vector<ParticleId> ring;
    for (int j = 0; j < around; ++j) {
      const double theta = j * dtheta + shift;
      const Vec3 at(layout.centre_radius_m * std::cos(theta), layout.centre_radius_m * std::sin(theta),
                    k == rows - 1 ? z_top_m : z_bottom_m + k * dz);
      // The bulk modulus enters only the Cundall step of NormK > 0 pairs; a
      // membrane's contacts use absolute stiffnesses (NormK < 0).
      state.particles.add(next, species, at, r, spec.density_kg_m3, 0.0, clamped);
      ring.push_back(next++);
    }
    layout.rings.push_back(std::move(ring));
  }
  const double k_b = bond_spring_N_m(spec);
  auto position = [&](ParticleId id) { return state.particles.position(Index(state.particles.size() - (next - id))); };
  auto bond = [&](ParticleId a, ParticleId b) {
    model.bonds.push_back({a, b, (position(b) - position(a)).norm(), k_b, spec.bond_damping_ratio, spec.wrinkles});
  };
  for (int k = 0; k < rows; ++k) {
    const std::vector<ParticleId>& ring = layout.rings[std::size_t(k)];
    for (int j = 0; j < around; ++j) bond(ring[std::size_t(j)], ring[std::size_t((j + 1) % around)]);
    if (k == rows - 1) break;
    // Strip to the ring above: that ring's sphere j + s lies between this
    // ring's j and j + 1 (s = 1 when this ring is the shifted one).
    const std::vector<ParticleId>& up = layout.rings[std::size_t(k + 1)];
    const int s = k % 2;
    for (int j = 0; j < around; ++j) {
      const ParticleId b0 = ring[std::size_t(j)], b1 = ring[std::size_t((j + 1) % around)];
      const ParticleId t0 = up[std::size_t((j + s) % around)], t1 = up[std::size_t((j + s + 1) % around)];
      bond(b0, t0);
      bond(b1, t0);
      // Counter-clockwise seen from outside: (b1 - b0) x (t0 - b0) points outwards.
      model.pressure_faces.push_back({b0, b1, t0});
      model.pressure_faces.push_back({t0, b1, t1});
    }
  }
  return layout;
}

MembraneGeometry membrane_geometry(const SimState& s, const MembraneLayout& layout) {
  const ParticleArrays& p = s.particles;
  const std::vector<Index>& at = s.ids.index_of_id;
  auto x = [&](ParticleId id) { return p.position(at[id]); };
  MembraneGeometry g;
  const std::size_t rows = layout.rings.size(), around = layout.rings.front().size();
  for (std::size_t k = 0; k + 1 < rows; ++k) {
    const std::size_t s_shift = k % 2;
    for (std::size_t j = 0; j < around; ++j) {
      const ParticleId b0 = layout.rings[k][j], b1 = layout.rings[k][(j + 1) % around];
      const ParticleId t0 = layout.rings[k + 1][(j + s_shift) % around];
      const ParticleId t1 = layout.rings[k + 1][(j + s_shift + 1) % around];
      for (const auto& [a, b, c] : {std::array{b0, b1, t0}, std::array{t0, b1, t1}}) {
        const Vec3 xa = x(a), xb = x(b), xc = x(c);
        const Vec3 area = 0.5 * (xb - xa).cross(xc - xa);
        const Vec3 centroid = (xa + xb + xc) / 3.0;
        // Flux of (x, y, 0) / 2, whose divergence is 1 and whose flux
        // through the horizontal end planes is 0.
        g.centre_volume_m3 += 0.5 * (centroid.x() * area.x() + centroid.y() * area.y());
        g.lateral_area_m2 += area.norm();
      }
    }
  }
  g.height_m = x(layout.rings.back().front()).z() - x(layout.rings.front().front()).z();
  // Offset the equal-volume cylinder, not the triangles: a wrinkled sleeve's
  // area overstates the surface the specimen fills.
  const double mean_radius = std::sqrt(g.centre_volume_m3 / (kPi * g.height_m));
  const double inner = mean_radius - layout.sphere_radius_m;
  g.inner_volume_m3 = kPi * inner * inner * g.height_m;
  return g;
}

std::vector<RingProfile> membrane_profile(const SimState& s, const MembraneLayout& layout) {
  const ParticleArrays& p = s.particles;
  const std::vector<Index>& at = s.ids.index_of_id;
  std::vector<RingProfile> out;
  for (const std::vector<ParticleId>& ring : layout.rings) {
    RingProfile rp;
    for (ParticleId id : ring) {
      const Index i = at[id];
      rp.z_m += p.z[i];
      rp.radius_m += std::hypot(p.x[i], p.y[i]);
    }
    rp.z_m /= double(ring.size());
    rp.radius_m /= double(ring.size());
    out.push_back(rp);
  }
  return out;
}

}  // namespace soilunit::lab
