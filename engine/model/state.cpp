#include "model/state.hpp"

#include <algorithm>

namespace soilunit {

IdMap id_map_of(const ParticleArrays& p) {
  IdMap map;
  ParticleId largest = 0;
  for (ParticleId id : p.id) largest = std::max(largest, id);
  map.index_of_id.assign(p.size() ? std::size_t(largest) + 1 : 0, IdMap::kUnmapped);
  for (std::size_t i = 0; i < p.size(); ++i) map.index_of_id[p.id[i]] = Index(i);
  return map;
}

void refresh_id_map(SimState& s) {
  if (s.ids.built_at_rebuild == s.rebuilds && s.ids.index_of_id.size() > 0) return;
  s.ids = id_map_of(s.particles);
  s.ids.built_at_rebuild = s.rebuilds;
}

}  // namespace soilunit
