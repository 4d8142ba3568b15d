// Random sequential insertion of spheres: each candidate is tested for
// overlap against every sphere placed so far, on a spatial hash in the
// cell's fractional coordinates (periodic images by wrapped bins). Scene
// files' "random" generator (io/scene_config.cpp) and the lab's random gases
// (lab/specimen.cpp) place their spheres through it; each keeps its own draws
// of candidate centres, so every seed gives the spheres it gave.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/domain.hpp"
#include "core/types.hpp"

namespace soilunit {

class RandomInsertion {
 public:
  /// Bins at least one largest diameter wide, so the 27 around a sphere hold
  /// every sphere it could touch (a copy of the domain is kept).
  RandomInsertion(const Domain& domain, double largest_radius_m);

  /// Some sphere placed so far overlaps this one (nearest periodic image).
  bool overlaps(const Vec3& position_m, double radius_m) const;
  /// Adds a sphere, overlapping or not (spheres that are there already).
  void insert(const Vec3& position_m, double radius_m);
  /// Adds the sphere unless it overlaps one placed so far; says which.
  bool try_insert(const Vec3& position_m, double radius_m) {
    if (overlaps(position_m, radius_m)) return false;
    insert(position_m, radius_m);
    return true;
  }

 private:
  std::array<std::int64_t, 3> bin_of(const Vec3& position_m) const;
  static std::uint64_t key(const std::array<std::int64_t, 3>& b) {
    return (static_cast<std::uint64_t>(b[0]) << 42) | (static_cast<std::uint64_t>(b[1]) << 21) |
           static_cast<std::uint64_t>(b[2]);
  }

  Domain domain_;
  Mat3 inverse_cell_;
  std::array<std::int64_t, 3> bins_{};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
  std::vector<Vec3> x_;
  std::vector<double> r_;
};

}  // namespace soilunit
