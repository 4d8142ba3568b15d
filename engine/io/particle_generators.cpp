#include "io/particle_generators.hpp"

#include "core/memory_budget.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "packing/random_insertion.hpp"

namespace soilunit::config {
namespace {

/// Uniform numbers from a seed, the same on every platform: std::mt19937_64 is
/// fully specified by the standard, the <random> distributions are not.
class UniformSampler {
 public:
  explicit UniformSampler(std::uint64_t seed) : engine_(seed) {}
  /// In [0, 1), from the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

 private:
  std::mt19937_64 engine_;
};

/// Appends particles with ids in generation order and checks each against
/// the domain: inside along non-periodic axes, wrapped into the cell along
/// periodic ones.
class ParticleSink {
 public:
  ParticleSink(const std::string& file, const SpeciesTable& table, const Domain& domain, ParticleArrays& particles)
      : file_(file), table_(table), domain_(domain), particles_(particles), inverse_cell_(domain.cell_m.inverse()) {
    axis_aligned_ = domain.cell_m.isDiagonal(0.0);
  }

  /// where: the generator's JSON path; what: the particle within it ("lattice site (0, 1, 2)").
  void add(std::uint16_t species, const Vec3& position_m, double radius_m, const Vec3& velocity_m_s,
           const Vec3& angular_velocity_rad_s, bool fixed, const std::string& where, const std::string& what) {
    add_placed(species, place_in_domain(position_m, where, what), radius_m, velocity_m_s, angular_velocity_rad_s,
               fixed);
  }

  /// Appends a particle whose position already went through place_in_domain.
  void add_placed(std::uint16_t species, const Vec3& position_m, double radius_m, const Vec3& velocity_m_s,
                  const Vec3& angular_velocity_rad_s, bool fixed) {
    const ParticleId id = static_cast<ParticleId>(particles_.size());
    const Species& s = table_.species[species];
    particles_.add(id, species, position_m, radius_m, s.density_kg_m3, s.bulk_modulus_Pa(), fixed);
    particles_.set_velocity(id, velocity_m_s);
    particles_.set_angular_velocity(id, angular_velocity_rad_s);
  }

  /// The position of the next particle wrapped into the cell along periodic
  /// axes; throws if it lies outside along a non-periodic one (the engine
  /// would stop at step 0).
  Vec3 place_in_domain(const Vec3& position_m, const std::string& where, const std::string& what) const {
    const std::string who = "particle " + std::to_string(particles_.size()) + " (" + what + ")";
    const Vec3 s = inverse_cell_ * (position_m - domain_.origin_m);
    Vec3 placed = position_m;
    for (int k = 0; k < 3; ++k) {
      if (domain_.periodic[k]) {
        if (s[k] < 0 || s[k] >= 1) placed -= std::floor(s[k]) * domain_.cell_m.col(k);
        continue;
      }
      if (s[k] >= 0 && s[k] <= 1) continue;
      if (axis_aligned_) {
        const double lo = domain_.origin_m[k], hi = lo + domain_.cell_m(k, k);
        throw InputError(file_, where,
                         who + " has " + kAxisNames[k] + " = " + format_number(position_m[k]) +
                             " m, outside the domain: along non-periodic axis " + kAxisNames[k] +
                             " its centre must lie in [" + format_number(lo) + ", " + format_number(hi) + "] m");
      }
      throw InputError(file_, where,
                       who + " at " + format_vec3(position_m) + " m is outside the domain: its fractional coordinate " +
                           format_number(s[k]) + " along non-periodic cell edge " + std::to_string(k) +
                           " must lie in [0, 1]");
    }
    return placed;
  }

  const Domain& domain() const { return domain_; }
  const ParticleArrays& particles() const { return particles_; }

 private:
  const std::string& file_;
  const SpeciesTable& table_;
  const Domain& domain_;
  ParticleArrays& particles_;
  Mat3 inverse_cell_;
  bool axis_aligned_ = true;
};

void generate_lattice(const Obj& o, const SpeciesTable& table, ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  const double radius = o.number("radius_m", positive("the radius"));
  const Vec3 origin = o.vec3("origin_m", any_finite("each coordinate"));
  o.require("spacing_m");
  const Vec3 spacing = o.get("spacing_m").is_number()
                           ? Vec3::Constant(o.number("spacing_m", positive("the lattice spacing")))
                           : o.vec3("spacing_m", positive("the lattice spacing"));
  o.require("counts");
  const json& counts_json = o.get("counts");
  if (!counts_json.is_array() || counts_json.size() != 3)
    o.fail(o.at("counts"), "expected three site counts [nx, ny, nz], got " + counts_json.dump());
  std::uint64_t counts[3];
  for (int k = 0; k < 3; ++k)
    counts[k] = o.checked_whole(counts_json[k], o.at("counts") + "/" + std::to_string(k), 1, "a site count");
  for (int k = 0; k < 3; ++k) {
    if (counts[k] > 1 && spacing[k] < 2 * radius)
      o.fail(o.at("spacing_m"), "spacing " + format_number(spacing[k]) + " m along " + kAxisNames[k] +
                                    " is less than the diameter " + format_number(2 * radius) +
                                    " m; neighbouring spheres would overlap");
  }
  const std::uint64_t sites = saturating_product(saturating_product(counts[0], counts[1]), counts[2]);
  const std::uint64_t max_count = o.whole("max_count", sites, 0, "max_count");
  if (const std::string why = particles_beyond_memory(std::min(sites, max_count)); !why.empty())
    o.fail(o.at("counts"), counts_json.dump() + " is not allowed: " + why);
  const double jitter = o.number("jitter_m", 0.0, non_negative("the position jitter"));
  const double velocity_jitter = o.number("velocity_jitter_m_s", 0.0, non_negative("the velocity jitter"));
  const Vec3 velocity = o.vec3("velocity_m_s", Vec3::Zero(), any_finite("each component"));
  UniformSampler rng(o.whole("seed", 1, 0, "the seed"));

  // x fastest, then y, then z: the bed fills layer by layer from the bottom.
  std::uint64_t made = 0;
  // Every loop stops at max_count: [1, 2^32, 2^32] sites with max_count 10
  // would otherwise spin through 1.8e19 empty rows.
  for (std::uint64_t iz = 0; iz < counts[2] && made < max_count; ++iz) {
    for (std::uint64_t iy = 0; iy < counts[1] && made < max_count; ++iy) {
      for (std::uint64_t ix = 0; ix < counts[0] && made < max_count; ++ix, ++made) {
        Vec3 p = origin + Vec3(ix * spacing.x(), iy * spacing.y(), iz * spacing.z());
        // Draw order per site: 3 position jitters, then 3 velocity jitters.
        if (jitter > 0)
          for (int k = 0; k < 3; ++k) p[k] += rng.uniform(-jitter, jitter);
        Vec3 v = velocity;
        if (velocity_jitter > 0)
          for (int k = 0; k < 3; ++k) v[k] += rng.uniform(-velocity_jitter, velocity_jitter);
        sink.add(species, p, radius, v, Vec3::Zero(), false, o.path(),
                 "lattice site (" + std::to_string(ix) + ", " + std::to_string(iy) + ", " + std::to_string(iz) + ")");
      }
    }
  }
}

/// Attempts per sphere before random insertion gives up (the region is full).
constexpr std::uint64_t kInsertionAttemptsPerSphere = 1000;
/// Jamming solid fraction of random sequential insertion of equal spheres.
constexpr double kRandomInsertionJamming = 0.38;

void generate_random(const Obj& o, const SpeciesTable& table, ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  double r_min = 0, r_max = 0;
  if (o.has("radius_m")) {
    if (o.has("radius_min_m") || o.has("radius_max_m"))
      o.fail(o.path(), "give \"radius_m\" or \"radius_min_m\" and \"radius_max_m\", not both");
    r_min = r_max = o.number("radius_m", positive("the radius"));
  } else {
    if (!o.has("radius_min_m") || !o.has("radius_max_m"))
      o.fail(o.path(), "give \"radius_m\" or both \"radius_min_m\" and \"radius_max_m\"");
    r_min = o.number("radius_min_m", positive("the smallest radius"));
    r_max = o.number("radius_max_m", positive("the largest radius"));
    if (r_max < r_min)
      o.fail(o.at("radius_max_m"), format_number(r_max) + " is not allowed; radius_max_m must be >= radius_min_m = " +
                                       format_number(r_min));
  }
  const std::uint64_t count = o.whole("count", 0, "the count");
  if (const std::string why = particles_beyond_memory(count); !why.empty())
    o.fail(o.at("count"), std::to_string(count) + " is not allowed: " + why);
  const Vec3 lo = o.vec3("region_min_m", any_finite("each coordinate"));
  const Vec3 hi = o.vec3("region_max_m", any_finite("each coordinate"));
  for (int k = 0; k < 3; ++k) {
    if (hi[k] - lo[k] < 2 * r_max)
      o.fail(o.at("region_max_m"), "the region is " + format_number(hi[k] - lo[k]) + " m wide along " + kAxisNames[k] +
                                       ", less than the largest diameter " + format_number(2 * r_max) + " m");
  }
  const bool no_overlap = o.boolean("no_overlap", true);
  // Random sequential insertion of equal spheres jams near a solid fraction
  // of 0.38 (Feder 1980; Torquato et al. 2006): past it the attempts of the
  // loop below would run out only after minutes. Refused at once instead.
  if (no_overlap) {
    const double region = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    const double fraction = double(count) * 4.0 / 3.0 * kPi * r_min * r_min * r_min / region;
    if (fraction > kRandomInsertionJamming)
      o.fail(o.at("count"), std::to_string(count) + " spheres of at least " + format_number(r_min) +
                                " m would fill " + format_number(fraction) + " of the region; random insertion "
                                "jams near " + format_number(kRandomInsertionJamming) +
                                ": enlarge the region or lower \"count\"");
  }
  UniformSampler rng(o.whole("seed", 1, 0, "the seed"));

  // Overlaps are avoided with every sphere already in the scene, from any generator.
  const ParticleArrays& existing = sink.particles();
  double largest = r_max;
  for (double r : existing.radius_m) largest = std::max(largest, r);
  RandomInsertion grid(sink.domain(), largest);
  if (no_overlap)
    for (std::size_t i = 0; i < existing.size(); ++i) grid.insert(existing.position(i), existing.radius_m[i]);

  std::uint64_t attempts = 0;
  for (std::uint64_t placed = 0; placed < count;) {
    if (attempts++ >= kInsertionAttemptsPerSphere * count)
      o.fail(o.path(), "placed only " + std::to_string(placed) + " of " + std::to_string(count) +
                           " spheres without overlap after " + std::to_string(attempts - 1) +
                           " attempts; enlarge the region or lower \"count\"");
    // Draw order per attempt: radius (polydisperse only), then x, y, z.
    const double r = r_max > r_min ? rng.uniform(r_min, r_max) : r_min;
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(lo[k] + r, hi[k] - r);
    p = sink.place_in_domain(p, o.path(),
                             "random sphere " + std::to_string(placed) + "; the region must lie inside the domain");
    if (no_overlap && !grid.try_insert(p, r)) continue;
    sink.add_placed(species, p, r, Vec3::Zero(), Vec3::Zero(), false);
    ++placed;
  }
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

/// Numbers of one CSV line, or false if some field is not a number.
bool parse_csv_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::stringstream fields(line);
  std::string field;
  while (std::getline(fields, field, ',')) {
    const std::string t = trim(field);
    double v = 0;
    const auto result = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || result.ec != std::errc() || result.ptr != t.data() + t.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return true;
}

/// A header names its columns: no field reads as a number, not even "nan" or
/// "inf" (a first row of numbers with a NaN in it is a bad row, not a header).
bool looks_like_header(const std::string& line) {
  std::stringstream fields(line);
  std::string field;
  while (std::getline(fields, field, ',')) {
    const std::string t = trim(field);
    char* end = nullptr;
    std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str()) return false;
  }
  return true;
}

void generate_from_file(const Obj& o, const SpeciesTable& table, const std::filesystem::path& base_dir,
                        ParticleSink& sink) {
  const std::uint16_t species = table.lookup(o, "species");
  const std::string name = o.string("path");
  const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                                : base_dir / name;
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    o.fail(o.at("path"), "\"" + path.string() + "\" is a directory, not a particle file");
  std::ifstream in(path);
  if (!in) o.fail(o.at("path"), "cannot open particle file \"" + path.string() + "\"");
  std::string line;
  std::vector<double> v;
  bool first_data_line = true;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = name + " line " + std::to_string(line_no);
    if (!parse_csv_numbers(t, v)) {
      // The first line may be a header such as "x_m,y_m,z_m,radius_m".
      if (first_data_line && looks_like_header(t)) {
        first_data_line = false;
        continue;
      }
      o.fail(o.at("path"), where + ": \"" + t + "\" is not a row of numbers x_m,y_m,z_m,radius_m[,vx,vy,vz]");
    }
    first_data_line = false;
    if (v.size() != 4 && v.size() != 7)
      o.fail(o.at("path"), where + ": expected 4 or 7 numbers (x_m,y_m,z_m,radius_m[,vx,vy,vz]), got " +
                               std::to_string(v.size()));
    if (!(v[3] > 0))
      o.fail(o.at("path"), where + ": radius " + format_number(v[3]) + " is not allowed; the radius must be > 0");
    const Vec3 velocity = v.size() == 7 ? Vec3(v[4], v[5], v[6]) : Vec3::Zero();
    sink.add(species, Vec3(v[0], v[1], v[2]), v[3], velocity, Vec3::Zero(), false, o.at("path"), where);
  }
}

void generate_list(const Obj& generator, const json& list, const SpeciesTable& table, ParticleSink& sink) {
  const std::string list_path = generator.at("list");
  if (!list.is_array()) generator.fail(list_path, "expected an array of particles, got " + list.dump());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Obj o(generator.file(), list[k], list_path + "/" + std::to_string(k),
                {"species", "position_m", "radius_m", "velocity_m_s", "angular_velocity_rad_s", "fixed"}, "a particle");
    const std::uint16_t species = table.lookup(o, "species");
    const Vec3 position = o.vec3("position_m", any_finite("each coordinate"));
    const double radius = o.number("radius_m", positive("the radius"));
    const Vec3 velocity = o.vec3("velocity_m_s", Vec3::Zero(), any_finite("each component"));
    const Vec3 spin = o.vec3("angular_velocity_rad_s", Vec3::Zero(), any_finite("each component"));
    const bool fixed = o.boolean("fixed", false);
    sink.add(species, position, radius, velocity, spin, fixed, o.at("position_m"), "list entry " + std::to_string(k));
  }
}

}  // namespace

void read_particles(const Obj& root, const SpeciesTable& table, const std::filesystem::path& base_dir,
                    SimState& state) {
  const json& generators = root.array("particles");
  ParticleSink sink(root.file(), table, state.domain, state.particles);
  for (std::size_t k = 0; k < generators.size(); ++k) {
    const std::string path = root.at("particles") + "/" + std::to_string(k);
    const json& g = generators[k];
    if (!g.is_object() || g.size() != 1)
      throw InputError(root.file(), path,
                       "a generator is an object with exactly one key: \"lattice\", \"random\", \"file\" or \"list\"; "
                       "got " + g.dump());
    const Obj holder(root.file(), g, path, {"lattice", "random", "file", "list"}, "a particle generator");
    if (holder.has("lattice")) {
      generate_lattice(holder.object("lattice",
                                     {"species", "radius_m", "origin_m", "spacing_m", "counts", "max_count",
                                      "jitter_m", "velocity_m_s", "velocity_jitter_m_s", "seed"},
                                     "a lattice generator"),
                       table, sink);
    } else if (holder.has("random")) {
      generate_random(holder.object("random",
                                    {"species", "radius_m", "radius_min_m", "radius_max_m", "count", "region_min_m",
                                     "region_max_m", "seed", "no_overlap"},
                                    "a random generator"),
                      table, sink);
    } else if (holder.has("file")) {
      generate_from_file(holder.object("file", {"path", "species"}, "a file generator"), table, base_dir, sink);
    } else {
      generate_list(holder, holder.get("list"), table, sink);
    }
  }
  if (state.particles.size() == 0)
    root.fail(root.at("particles"), "the generators made no particles; a scene needs at least one");
  if (state.particles.size() > std::numeric_limits<ParticleId>::max())
    root.fail(root.at("particles"), "too many particles for 32-bit ids");
}

}  // namespace soilunit::config
