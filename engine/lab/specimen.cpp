#include "lab/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "core/error.hpp"
#include "io/json_reader.hpp"
#include "io/output.hpp"
#include "packing/random_insertion.hpp"

namespace soilunit::lab {

std::vector<std::size_t> particles_per_class(const SpecimenSpec& spec) {
  const std::size_t k = spec.grains.size();
  std::vector<double> weight(k);
  double total = 0;
  for (std::size_t c = 0; c < k; ++c) {
    weight[c] = spec.grains[c].volume_fraction / std::pow(spec.grains[c].radius_m, 3);
    total += weight[c];
  }
  std::vector<std::size_t> count(k, 0);
  std::size_t assigned = 0;
  for (std::size_t c = 0; c + 1 < k; ++c) {
    count[c] = std::size_t(std::llround(double(spec.particles) * weight[c] / total));
    assigned += count[c];
  }
  count[k - 1] = spec.particles > assigned ? spec.particles - assigned : 0;
  return count;
}

namespace {

/// The sampler of the region a random gas fills; the overlap test wraps
/// across the state's periodic axes.
struct GasRegion {
  /// A candidate centre for a sphere of radius r, from three or more uniform draws.
  std::function<Vec3(std::mt19937_64&, std::uniform_real_distribution<double>&, double radius_m)> draw;
};

/// Random sequential addition of the spec's spheres into `region`, largest
/// spheres first (they are the hardest to fit), the overlap test against the
/// state's cell (packing/random_insertion.hpp). Deterministic for a given spec.
void add_random_spheres(const SpecimenSpec& spec, const GasRegion& region, SimState& state) {
  const std::vector<std::size_t> count = particles_per_class(spec);
  double r_max = 0;
  for (const GrainClass& g : spec.grains) r_max = std::max(r_max, g.radius_m);
  std::vector<std::size_t> order(count.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return spec.grains[a].radius_m > spec.grains[b].radius_m; });
  RandomInsertion placed_so_far(state.domain, r_max);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ParticleId next_id = 0;
  for (std::size_t c : order) {
    const GrainClass& g = spec.grains[c];
    for (std::size_t n = 0; n < count[c]; ++n) {
      bool placed = false;
      for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
        const Vec3 x = region.draw(rng, unit, g.radius_m);
        if (!placed_so_far.try_insert(x, g.radius_m)) continue;
        state.particles.add(next_id++, std::uint16_t(c), x, g.radius_m, g.material.density_kg_m3,
                            g.material.bulk_modulus_Pa(), false);
        placed = true;
      }
      if (!placed)
        throw InputError("", "/specimen/initial_solid_fraction",
                         "could not place sphere " + std::to_string(next_id) + " without overlap at solid fraction " +
                             std::to_string(spec.initial_solid_fraction) + "; lower it (random addition jams near 0.38)");
    }
  }
}

double spec_solid_volume_m3(const SpecimenSpec& spec) {
  const std::vector<std::size_t> count = particles_per_class(spec);
  double solid = 0;
  for (std::size_t c = 0; c < count.size(); ++c) solid += double(count[c]) * 4.0 / 3.0 * kPi * std::pow(spec.grains[c].radius_m, 3);
  return solid;
}

}  // namespace

SimState make_random_gas(const SpecimenSpec& spec) {
  const double side = std::cbrt(spec_solid_volume_m3(spec) / spec.initial_solid_fraction / spec.cell_aspect);
  const double height = spec.cell_aspect * side;  // exactly `side` for a cube
  SimState state;
  state.domain.origin_m = Vec3::Zero();
  state.domain.cell_m = Vec3(side, side, height).asDiagonal();
  state.domain.periodic = {true, true, true};
  GasRegion region;
  region.draw = [side, height](std::mt19937_64& rng, std::uniform_real_distribution<double>& unit, double) {
    // z, y, x: the order in which GCC evaluated the three draws when they
    // were the arguments of one constructor call (unspecified in C++), kept
    // so that every seed gives the specimens, and the library rows, it gave.
    const double z = unit(rng), y = unit(rng), x = unit(rng);
    return Vec3(x * side, y * side, z * height);
  };
  add_random_spheres(spec, region, state);
  return state;
}

SimState make_cylinder_gas(const SpecimenSpec& spec, double container_radius_m) {
  double r_max = 0;
  for (const GrainClass& g : spec.grains) r_max = std::max(r_max, g.radius_m);
  if (!(container_radius_m > 2 * r_max))
    throw InputError("", "/packing/container/radius_m",
                     std::to_string(container_radius_m) + " m is not allowed; the container must be wider than the "
                                                          "largest sphere (radius_m > " + std::to_string(2 * r_max) + ")");
  const double height = spec_solid_volume_m3(spec) / (spec.initial_solid_fraction * kPi * container_radius_m * container_radius_m);
  SimState state;
  // A non-periodic bounding box with room to spare around the vessel: a
  // sphere leaving it stops the run (domain.hpp).
  const double margin = 4 * r_max;
  state.domain.origin_m = Vec3(-container_radius_m - margin, -container_radius_m - margin, -margin);
  state.domain.cell_m = Vec3(2 * (container_radius_m + margin), 2 * (container_radius_m + margin),
                             height + 2 * margin).asDiagonal();
  GasRegion region;
  region.draw = [container_radius_m, height](std::mt19937_64& rng, std::uniform_real_distribution<double>& unit,
                                              double r) {
    const double reach = container_radius_m - r;
    for (;;) {  // uniform in the disc of radius R - r by rejection from its square
      const double a = 2 * unit(rng) - 1, b = 2 * unit(rng) - 1, c = unit(rng);
      if (a * a + b * b <= 1) return Vec3(a * reach, b * reach, r + c * height);
    }
  };
  add_random_spheres(spec, region, state);
  return state;
}

double solid_volume_m3(const SimState& s) {
  double v = 0;
  for (double r : s.particles.radius_m) v += 4.0 / 3.0 * kPi * r * r * r;
  return v;
}

double void_ratio(const SimState& s) {
  const double solid = solid_volume_m3(s);
  return (s.domain.volume_m3() - solid) / solid;
}

double relative_density(double e, const VoidRatioBounds& b) { return (b.e_max - e) / (b.e_max - b.e_min); }

void scale_specimen(Specimen& sp, double factor) {
  SimState scaled;
  scaled.domain = sp.state.domain;
  scaled.domain.origin_m *= factor;
  scaled.domain.cell_m *= factor;
  const ParticleArrays& p = sp.state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Species& m = sp.species.at(p.species[i]);
    scaled.particles.add(p.id[i], p.species[i], p.position(Index(i)) * factor, p.radius_m[i] * factor,
                         m.density_kg_m3, m.bulk_modulus_Pa(), p.fixed[i] != 0);
  }
  sp.state = std::move(scaled);
}

namespace {

using json = nlohmann::json;
constexpr const char* kFormat = "soilunit-specimen";
constexpr int kFormatVersion = 1;

}  // namespace

void save_specimen(const std::filesystem::path& path, const Specimen& sp) {
  const ParticleArrays& p = sp.state.particles;
  // Particles in id order, so a specimen file does not depend on the last sort.
  std::vector<Index> order(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = Index(k);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return p.id[a] < p.id[b]; });
  json particles = {{"id", json::array()}, {"species", json::array()}, {"radius_m", json::array()},
                    {"x_m", json::array()}, {"y_m", json::array()},     {"z_m", json::array()}};
  for (Index i : order) {
    particles["id"].push_back(p.id[i]);
    particles["species"].push_back(p.species[i]);
    particles["radius_m"].push_back(p.radius_m[i]);
    particles["x_m"].push_back(p.x[i]);
    particles["y_m"].push_back(p.y[i]);
    particles["z_m"].push_back(p.z[i]);
  }
  json species = json::array();
  for (const Species& s : sp.species)
    species.push_back({{"name", s.name},
                       {"density_kg_m3", s.density_kg_m3},
                       {"youngs_modulus_Pa", s.youngs_modulus_Pa},
                       {"poisson_ratio", s.poisson_ratio}});
  json cell = json::array();
  for (int k = 0; k < 3; ++k) cell.push_back({sp.state.domain.cell_m(0, k), sp.state.domain.cell_m(1, k), sp.state.domain.cell_m(2, k)});
  const json doc = {{"format", kFormat},
                    {"format_version", kFormatVersion},
                    {"species", species},
                    {"cell_m", cell},
                    {"origin_m", {sp.state.domain.origin_m.x(), sp.state.domain.origin_m.y(), sp.state.domain.origin_m.z()}},
                    {"periodic", {sp.state.domain.periodic[0], sp.state.domain.periodic[1], sp.state.domain.periodic[2]}},
                    {"provenance", sp.provenance},
                    {"particles", particles}};
  AtomicFile file(path);
  file.stream() << doc.dump() << '\n';
  file.commit();
}

Specimen load_specimen(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = config::read_input_file(path, "specimen");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file, "", std::string("malformed JSON: ") + e.what());
  }
  auto need = [&](const json& o, const char* key, const std::string& at) -> const json& {
    if (!o.is_object() || !o.contains(key)) throw InputError(file, at, std::string("missing key \"") + key + "\"");
    return o.at(key);
  };
  if (!doc.is_object() || doc.value("format", "") != kFormat)
    throw InputError(file, "/format", std::string("not a specimen file; expected \"format\": \"") + kFormat + "\"");
  if (doc.value("format_version", 0) != kFormatVersion)
    throw InputError(file, "/format_version",
                     doc.value("format_version", json()).dump() + " is not supported; this soilunit reads version " +
                         std::to_string(kFormatVersion));
  Specimen sp;
  try {
    for (const json& s : need(doc, "species", "")) {
      Species x;
      x.name = s.at("name").get<std::string>();
      x.density_kg_m3 = s.at("density_kg_m3").get<double>();
      x.youngs_modulus_Pa = s.at("youngs_modulus_Pa").get<double>();
      x.poisson_ratio = s.at("poisson_ratio").get<double>();
      sp.species.push_back(x);
    }
    const json& cell = need(doc, "cell_m", "");
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) sp.state.domain.cell_m(r, k) = cell.at(k).at(r).get<double>();
    const json& origin = need(doc, "origin_m", "");
    for (int k = 0; k < 3; ++k) sp.state.domain.origin_m[k] = origin.at(k).get<double>();
    const json& periodic = need(doc, "periodic", "");
    for (int k = 0; k < 3; ++k) sp.state.domain.periodic[k] = periodic.at(k).get<bool>();
    sp.provenance = doc.value("provenance", json::object());
    const json& p = need(doc, "particles", "");
    const std::size_t n = need(p, "id", "/particles").size();
    for (const char* key : {"species", "radius_m", "x_m", "y_m", "z_m"})
      if (need(p, key, "/particles").size() != n)
        throw InputError(file, std::string("/particles/") + key, "has a different length from /particles/id");
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint16_t s = p["species"][i].get<std::uint16_t>();
      if (s >= sp.species.size())
        throw InputError(file, "/particles/species/" + std::to_string(i), "names species " + std::to_string(s) +
                                                                               "; the file defines " +
                                                                               std::to_string(sp.species.size()));
      sp.state.particles.add(p["id"][i].get<ParticleId>(), s,
                             Vec3(p["x_m"][i].get<double>(), p["y_m"][i].get<double>(), p["z_m"][i].get<double>()),
                             p["radius_m"][i].get<double>(), sp.species[s].density_kg_m3,
                             sp.species[s].bulk_modulus_Pa(), false);
    }
  } catch (const json::exception& e) {
    throw InputError(file, "", std::string("malformed specimen: ") + e.what());
  }
  return sp;
}

}  // namespace soilunit::lab
