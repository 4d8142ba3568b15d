#include "packing/random_insertion.hpp"

#include <algorithm>
#include <cmath>

namespace soilunit {

RandomInsertion::RandomInsertion(const Domain& domain, double largest_radius_m)
    : domain_(domain), inverse_cell_(domain.cell_m.inverse()) {
  for (int k = 0; k < 3; ++k) {
    const double bins = std::floor(domain.width(k) / (2 * largest_radius_m));
    bins_[k] = static_cast<std::int64_t>(std::clamp(bins, 1.0, 1.0e6));
  }
}

void RandomInsertion::insert(const Vec3& position_m, double radius_m) {
  cells_[key(bin_of(position_m))].push_back(static_cast<std::uint32_t>(x_.size()));
  x_.push_back(position_m);
  r_.push_back(radius_m);
}

bool RandomInsertion::overlaps(const Vec3& position_m, double radius_m) const {
  const auto b = bin_of(position_m);
  const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        std::array<std::int64_t, 3> n = {b[0] + dx, b[1] + dy, b[2] + dz};
        bool valid = true;
        for (int k = 0; k < 3; ++k) {
          if (domain_.periodic[k]) n[k] = ((n[k] % bins_[k]) + bins_[k]) % bins_[k];
          else if (n[k] < 0 || n[k] >= bins_[k]) valid = false;
        }
        if (!valid) continue;
        const auto it = cells_.find(key(n));
        if (it == cells_.end()) continue;
        for (std::uint32_t other : it->second) {
          Vec3 ds = inverse_cell_ * (x_[other] - domain_.origin_m) - s;
          for (int k = 0; k < 3; ++k)
            if (domain_.periodic[k]) ds[k] -= std::round(ds[k]);  // nearest image
          const double reach = radius_m + r_[other];
          if ((domain_.cell_m * ds).squaredNorm() < reach * reach) return true;
        }
      }
  return false;
}

std::array<std::int64_t, 3> RandomInsertion::bin_of(const Vec3& position_m) const {
  const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
  std::array<std::int64_t, 3> b;
  for (int k = 0; k < 3; ++k) {
    const double wrapped = domain_.periodic[k] ? s[k] - std::floor(s[k]) : s[k];
    b[k] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(wrapped * bins_[k])), 0, bins_[k] - 1);
  }
  return b;
}

}  // namespace soilunit
