#include "assembly/body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "assembly/region_fill.hpp"
#include "step/simulation.hpp"

namespace soilunit::assembly {
namespace {

bool same_law(const ContactLawOptions& a, const ContactLawOptions& b) {
  return a.normal_law == b.normal_law && a.friction_combination == b.friction_combination &&
         a.clamp_normal_force == b.clamp_normal_force && a.dialect == b.dialect &&
         a.sub_models.normal == b.sub_models.normal && a.sub_models.damping == b.sub_models.damping &&
         a.sub_models.tangential == b.sub_models.tangential && a.sub_models.rolling == b.sub_models.rolling &&
         a.sub_models.limit_damping == b.sub_models.limit_damping;
}

/// Where a model species comes from: its unit and its grain class there.
struct SpeciesOrigin {
  std::size_t unit;
  std::size_t grain_class;
};

}  // namespace

std::vector<std::uint16_t> region_of_species(const AssemblySpec& spec) {
  std::vector<std::uint16_t> out;
  for (std::size_t r = 0; r < spec.regions.size(); ++r)
    out.insert(out.end(), spec.units.at(spec.regions[r].unit).config.specimen.grains.size(), std::uint16_t(r));
  out.push_back(std::uint16_t(spec.regions.size()));
  return out;
}

double expected_spheres(const AssemblySpec& spec) {
  double n = 0;
  for (const RegionFill& r : spec.regions)
    n += expected_tiled_spheres(spec.units.at(r.unit).tile.state, r.box, spec.container);
  return n;
}

Body compose_body(const AssemblySpec& spec) {
  if (spec.regions.empty()) throw std::invalid_argument("an assembly needs at least one region");
  const lab::LabConfig& first = spec.units.at(spec.regions[0].unit).config;
  for (const AssemblyUnit& u : spec.units) {
    if (!same_law(u.config.law, first.law))
      throw std::invalid_argument(u.label + " uses another contact law than " + spec.units[0].label +
                                  " (dialect, normal law and friction rule must agree across one body)");
    if (u.config.law.dialect != Dialect::kLsDyna && spec.units.size() > 1)
      throw std::invalid_argument(u.label + " is in another engine's dialect, which has no mixing rule for unlike "
                                  "pairs: a body in a dialect is made of one soil unit");
  }
  if (first.law.dialect != Dialect::kLsDyna && spec.settle.wall_mu_sliding)
    throw std::invalid_argument("settle.wall_mu_sliding sets the report's law's sliding friction; this body is in "
                                "another engine's dialect (its walls meet each grain with the grain's own pair)");
  Body body;
  std::vector<SpeciesOrigin> origin;
  std::vector<Species> species;
  for (std::size_t r = 0; r < spec.regions.size(); ++r) {
    const AssemblyUnit& u = spec.units.at(spec.regions[r].unit);
    const std::vector<Species> own = u.config.species();
    for (std::size_t k = 0; k < own.size(); ++k) {
      Species s = own[k];
      s.name = spec.regions[r].name + "/" + s.name;
      species.push_back(s);
      origin.push_back({spec.regions[r].unit, k});
      body.unit_of_species.push_back(spec.regions[r].unit);
      body.radius_of_species_m.push_back(u.config.specimen.grains[k].radius_m);
    }
  }
  if (species.size() + 1 > 64) throw std::invalid_argument("an assembly holds at most 63 species (regions x grain classes)");
  body.wall_species = std::uint16_t(species.size());
  Species wall = species[0];
  wall.name = "container";
  species.push_back(wall);
  origin.push_back(origin[0]);
  body.region_of_species = region_of_species(spec);
  body.unit_of_species.push_back(origin[0].unit);
  body.radius_of_species_m.push_back(body.radius_of_species_m[0]);

  // Pair coefficients, n x n.
  const std::size_t n = species.size();
  const bool dialect = first.law.dialect != Dialect::kLsDyna;
  auto own_pair = [&](const SpeciesOrigin& o, std::size_t a, std::size_t b) -> std::size_t {
    return a * spec.units[o.unit].config.species().size() + b;
  };
  SimModel& m = body.model;
  m.source = spec.source.empty() ? "assembly" : spec.source;
  m.species = species;
  m.law = first.law;
  if (dialect) m.dialect_pairs.resize(n * n);
  else m.pair_coefficients.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const bool wall_pair = a == body.wall_species || b == body.wall_species;
      const SpeciesOrigin& oa = origin[a];
      const SpeciesOrigin& ob = origin[b];
      const lab::StageModel& sa = spec.units[oa.unit].config.test;
      const lab::StageModel& sb = spec.units[ob.unit].config.test;
      if (wall_pair) {
        const SpeciesOrigin& grain = a == body.wall_species ? ob : oa;
        const lab::StageModel& sg = spec.units[grain.unit].config.test;
        const std::size_t self = own_pair(grain, grain.grain_class, grain.grain_class);
        if (dialect) {
          m.dialect_pairs[a * n + b] = sg.dialect_pairs.at(self);
        } else {
          PairCoefficients c = sg.pair_coefficients.at(self);
          if (spec.settle.wall_mu_sliding) c.mu_sliding = *spec.settle.wall_mu_sliding, c.mu_jamming = 0;
          m.pair_coefficients[a * n + b] = c;
        }
      } else if (oa.unit == ob.unit) {
        const std::size_t k = own_pair(oa, oa.grain_class, ob.grain_class);
        if (dialect) m.dialect_pairs[a * n + b] = sa.dialect_pairs.at(k);
        else m.pair_coefficients[a * n + b] = sa.pair_coefficients.at(k);
      } else {
        m.pair_coefficients[a * n + b] =
            mix_pair_coefficients(sa.pair_coefficients.at(own_pair(oa, oa.grain_class, oa.grain_class)),
                                  sb.pair_coefficients.at(own_pair(ob, ob.grain_class, ob.grain_class)));
      }
    }
  m.time_step_factor = first.time_step_factor;
  for (const AssemblyUnit& u : spec.units) m.time_step_factor = std::min(m.time_step_factor, u.config.time_step_factor);
  m.gravity_m_s2 = Vec3(0, 0, -spec.settle.gravity_m_s2);
  m.walls = container_walls(spec.container, body.wall_species);
  m.local_damping = spec.settle.local_damping;
  return body;
}

Body build_body(const AssemblySpec& spec) {
  Body body = compose_body(spec);
  const std::vector<Species>& species = body.model.species;
  std::vector<std::uint16_t> offset(spec.regions.size());
  for (std::size_t r = 1; r < spec.regions.size(); ++r)
    offset[r] = std::uint16_t(offset[r - 1] + spec.units.at(spec.regions[r - 1].unit).config.specimen.grains.size());

  // The spheres, region by region, then the seams cleared.
  std::vector<PlacedSphere> placed;
  double largest_radius = 0;
  for (std::size_t r = 0; r < spec.regions.size(); ++r) {
    const std::size_t before = placed.size();
    tile_region(spec.units[spec.regions[r].unit].tile.state, tiling_origin_m(spec.container), spec.regions[r].box,
                spec.container, offset[r], std::uint16_t(r), placed);
    if (placed.size() == before)
      throw std::invalid_argument("region \"" + spec.regions[r].name + "\" holds no sphere of its unit's tile");
  }
  body.spheres_tiled = placed.size();
  double allowed = 0;
  for (const AssemblyUnit& u : spec.units) allowed = std::max(allowed, largest_overlap_m(u.tile.state));
  // A hair above the tiles' own deepest contact: a seam contact that is one
  // of them differs from it only by rounding.
  body.spheres_dropped = drop_seam_overlaps(placed, spec.container, allowed * (1 + 1e-9) + 1e-15);
  for (const PlacedSphere& s : placed) largest_radius = std::max(largest_radius, s.radius_m);
  body.state.domain = container_domain(spec.container, 4 * largest_radius);
  ParticleArrays& p = body.state.particles;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Species& s = species[placed[i].species];
    p.add(ParticleId(i), placed[i].species, placed[i].centre_m, placed[i].radius_m, s.density_kg_m3,
          s.bulk_modulus_Pa(), false);
  }
  return body;
}

Body body_from_saved(const AssemblySpec& spec, const lab::Specimen& saved) {
  Body body = compose_body(spec);
  const std::vector<Species>& species = body.model.species;
  if (saved.species.size() != species.size())
    throw std::invalid_argument("holds " + std::to_string(saved.species.size()) + " species; the scene's body has " +
                                std::to_string(species.size()) + " (regions x grain classes, and the walls)");
  for (std::size_t k = 0; k < species.size(); ++k)
    if (saved.species[k].name != species[k].name)
      throw std::invalid_argument("species " + std::to_string(k) + " is \"" + saved.species[k].name +
                                  "\"; the scene's is \"" + species[k].name + "\"");
  body.state.domain = saved.state.domain;
  const ParticleArrays& from = saved.state.particles;
  ParticleArrays& p = body.state.particles;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Vec3 x = from.position(Index(i));
    // A settled sphere presses into the floor and walls by its contact's
    // overlap: a twentieth of its radius is far deeper than any at rest.
    if (from.species[i] == body.wall_species || !sphere_inside(spec.container, x, 0.95 * from.radius_m[i]))
      throw std::invalid_argument("sphere " + std::to_string(from.id[i]) + " lies outside the scene's container");
    const Species& s = species[from.species[i]];
    p.add(from.id[i], from.species[i], x, from.radius_m[i], s.density_kg_m3, s.bulk_modulus_Pa(), false);
  }
  body.spheres_tiled = from.size();
  return body;
}

lab::DepositionResult settle_body(Body& body, const SettleSettings& settings, const SettleObserver& observe) {
  if (!(settings.soft_start_stiffness > 0 && settings.soft_start_stiffness <= 1))
    throw std::invalid_argument("settle.soft_start_stiffness must be in (0, 1]");
  if (!(settings.stiffening_local_damping >= 0 && settings.stiffening_local_damping < 1))
    throw std::invalid_argument("settle.stiffening_local_damping must be in [0, 1)");
  if (settings.soft_start_stiffness < 1 &&
      (body.model.law.dialect != Dialect::kLsDyna || body.model.law.normal_law != NormalLaw::kLinear))
    throw std::invalid_argument("settle.soft_start_stiffness scales the linear law's NormK; this body's law has none "
                                "(another engine's dialect, or Hertz-Mindlin)");
  lab::DepositionSettings d;
  d.gravity_m_s2 = settings.gravity_m_s2;
  d.unbalanced_force_tolerance = settings.unbalanced_force_tolerance;
  d.kinetic_energy_tolerance = settings.kinetic_energy_tolerance;
  d.check_every_steps = settings.check_every_steps;
  d.wait_for_motion = true;
  d.check_at_once = settings.from_rest;
  // The soft start's stages: the factor, then up to 1 by kStagesPerDecade
  // per tenfold. One jump to the full stiffness would release the soft
  // overlaps' surplus at once (measured: a 1,964-sphere layer jumped from
  // 0.01 to 1 rearranged for 880,000 steps); small ratios release little.
  constexpr double kStagesPerDecade = 5;
  const double decades = -std::log10(settings.soft_start_stiffness);
  const int stages = settings.soft_start_stiffness < 1 ? int(std::ceil(decades * kStagesPerDecade)) : 0;
  lab::DepositionResult total;
  for (int k = 0; k <= stages; ++k) {
    const double factor = k == 0 ? settings.soft_start_stiffness
                                 : std::pow(10.0, -decades * (1.0 - double(k) / std::max(stages, 1)));
    SimModel model = body.model;
    if (k > 0) model.local_damping = settings.stiffening_local_damping;
    if (k < stages)  // NormK scales k_N, k_T = ShearK k_N and the critical step (a negative NormK, k_N itself, too)
      for (PairCoefficients& c : model.pair_coefficients) c.norm_k *= factor;
    d.max_steps = settings.max_steps - total.steps;
    Simulation sim(std::move(model), std::move(body.state));
    lab::DepositionObserver on_check;
    if (observe)
      on_check = [&](const lab::DepositionResult& now) {
        observe(SettleProgress{k, stages, factor, total.steps + now.steps, now});
      };
    const lab::DepositionResult r = lab::deposit_under_gravity(sim, d, on_check);
    total.steps += r.steps;
    total.wall_s += r.wall_s;
    total.converged = r.converged;
    total.unbalanced_force_ratio = r.unbalanced_force_ratio;
    total.kinetic_energy_ratio = r.kinetic_energy_ratio;
    body.time_step_s = sim.dt_s();
    if (k == 0 && stages > 0) {
      body.soft_start_stages = stages;
      body.soft_start_steps = r.steps;
      body.soft_start_time_step_s = sim.dt_s();
    }
    body.state = std::move(sim).take_state();
    if (!r.converged || total.steps >= settings.max_steps) {
      total.converged = total.converged && k == stages;
      break;
    }
    // After a stiffening the body was at rest: the rule applies at once.
    d.check_at_once = true;
  }
  return total;
}

}  // namespace soilunit::assembly
