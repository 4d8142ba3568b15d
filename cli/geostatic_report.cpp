#include "geostatic_report.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "assembly/geostatic.hpp"
#include "io/output.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

/// The region most of the REV's particles belong to (-1 when empty).
int majority_region(const assembly::Rev& rev, const SimState& s, const std::vector<std::uint16_t>& region_of_species) {
  std::map<int, std::size_t> count;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (rev.contains(s.particles.position(Index(i)))) ++count[region_of_species[s.particles.species[i]]];
  int best = -1;
  std::size_t most = 0;
  for (const auto& [region, n] : count)
    if (n > most) best = region, most = n;
  return best;
}

double jaky_k0(double phi_deg) { return std::isfinite(phi_deg) ? 1.0 - std::sin(phi_deg * kPi / 180.0) : NAN; }

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// A CSV cell: the number to 10 digits, empty where there is none (NaN).
std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// One CSV of REV rows, and the same rows as JSON.
json write_rev_rows(const std::string& file, const std::vector<assembly::RevStress>& rows, const SimState& s,
                    const std::vector<std::uint16_t>& region_of_species, const calibrator::AssemblyScene& scene,
                    const assembly::Overburden& overburden, double surface_m, double unit_weight_N_m3,
                    StagedOutputDir& out) {
  AtomicFile f(out.file(file));
  std::ostream& o = f.stream();
  o.precision(10);
  o << "name,z_lo_m,z_hi_m,depth_m,particles,solid_fraction,sigma_xx_Pa,sigma_yy_Pa,sigma_zz_Pa,sigma_h_Pa,K0,"
       "overburden_Pa,gamma_z_Pa,region,jaky_K0\n";
  json out_rows = json::array();
  for (const assembly::RevStress& r : rows) {
    const double z = r.rev.centre_z_m(), depth = surface_m - z;
    const int region = majority_region(r.rev, s, region_of_species);
    const double jaky = region >= 0 ? jaky_k0(scene.units[scene.spec.regions[region].unit].phi_peak_deg) : NAN;
    const std::string region_name = region >= 0 ? scene.spec.regions[region].name : "";
    o << r.rev.name << ',' << r.rev.box.lo_m.z() << ',' << r.rev.box.hi_m.z() << ',' << depth << ',' << r.particles << ','
      << r.solid_fraction << ',' << r.stress_Pa(0, 0) << ',' << r.stress_Pa(1, 1) << ',' << r.stress_Pa(2, 2) << ','
      << r.sigma_h_Pa() << ',' << cell(r.k0()) << ',' << overburden.above_Pa(z) << ',' << unit_weight_N_m3 * depth << ','
      << region_name << ',' << cell(jaky) << '\n';
    out_rows.push_back({{"name", r.rev.name},
                        {"z_lo_m", r.rev.box.lo_m.z()},
                        {"z_hi_m", r.rev.box.hi_m.z()},
                        {"depth_m", depth},
                        {"particles", r.particles},
                        {"sigma_xx_Pa", r.stress_Pa(0, 0)},
                        {"sigma_yy_Pa", r.stress_Pa(1, 1)},
                        {"sigma_zz_Pa", r.stress_Pa(2, 2)},
                        {"K0", number_or_null(r.k0())},
                        {"overburden_Pa", overburden.above_Pa(z)},
                        {"gamma_z_Pa", unit_weight_N_m3 * depth},
                        {"region", region_name},
                        {"jaky_K0", number_or_null(jaky)}});
  }
  f.commit();
  return out_rows;
}

/// Legacy VTK POLYDATA: each sphere with its region, radius and stress
/// tensor (its moment over its share of the region's volume, V_i / (1 - n)).
void write_body_vtk(const std::string& file, const SimState& s, const std::vector<std::uint16_t>& region_of_species,
                    const std::vector<Mat3>& moments, const std::vector<double>& region_porosity, StagedOutputDir& out) {
  AtomicFile f(out.file(file));
  std::ostream& o = f.stream();
  const ParticleArrays& p = s.particles;
  const std::size_t n = p.size();
  o.precision(9);
  o << "# vtk DataFile Version 3.0\nsoilunit assembly\nASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
  for (std::size_t i = 0; i < n; ++i) o << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << '\n';
  o << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) o << "1 " << i << '\n';
  o << "POINT_DATA " << n << "\nSCALARS region int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << region_of_species[p.species[i]] << '\n';
  o << "SCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << p.radius_m[i] << '\n';
  o << "TENSORS stress_Pa double\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t region = region_of_species[p.species[i]];
    const double porosity = region < region_porosity.size() ? region_porosity[region] : 0.4;
    const double volume = 4.0 / 3.0 * kPi * std::pow(p.radius_m[i], 3) / (1.0 - porosity);
    const Mat3 sigma = moments[i] / volume;
    for (int a = 0; a < 3; ++a) o << sigma(a, 0) << ' ' << sigma(a, 1) << ' ' << sigma(a, 2) << '\n';
  }
  f.commit();
}

}  // namespace

bool is_geostatic_output(const std::string& name) {
  return name == "revs.csv" || name == "grid.csv" || name == "regions.csv" || name == "body.vtk" ||
         name == "summary.json" || name == "geostatic.png";
}

bool is_assembly_output(const std::string& name) { return is_geostatic_output(name) || name == "body.json"; }

bool is_lammps_body_deck_output(const std::string& name) {
  return name == "body.data" || name == "in.settle" || name == "body.dump" || name == "settle.txt" ||
         name == "log.lammps";
}

json write_geostatic_report(const SimState& s, const std::vector<Mat3>& moments, const std::vector<std::uint16_t>& region_of_species,
                            const calibrator::AssemblyScene& scene, StagedOutputDir& out) {
  const assembly::Container& c = scene.spec.container;
  const double g = scene.spec.settle.gravity_m_s2;
  const assembly::BulkVolumes bulk = assembly::bulk_volumes(s, c);
  double weight = 0;
  for (double m : s.particles.mass_kg) weight += m * g;
  const double unit_weight = bulk.total_m3 > 0 ? weight / bulk.total_m3 : 0.0;
  const assembly::Overburden overburden(s, g, c.footprint_area_m2());

  // Regions: porosity of each one's own packing beside its library value.
  json regions = json::array();
  std::vector<double> porosity;
  {
    AtomicFile f(out.file("regions.csv"));
    std::ostream& o = f.stream();
    o.precision(10);
    o << "region,unit,soil_unit_id,particles,porosity,library_porosity,phi_peak_deg,jaky_K0,slab_lo_m,slab_hi_m\n";
    for (std::size_t r = 0; r < scene.spec.regions.size(); ++r) {
      const assembly::RegionFill& fill = scene.spec.regions[r];
      const calibrator::SceneUnit& unit = scene.units[fill.unit];
      const assembly::RegionPorosity rp =
          assembly::region_porosity(s, region_of_species, std::uint16_t(r), fill.box, c);
      porosity.push_back(rp.porosity);
      const double library_porosity = unit.void_ratio / (1 + unit.void_ratio);
      o << fill.name << ',' << scene.spec.units[fill.unit].label << ','
        << (unit.soil_unit_id ? std::to_string(*unit.soil_unit_id) : "") << ',' << rp.particles << ',' << rp.porosity
        << ',' << cell(library_porosity) << ',' << cell(unit.phi_peak_deg) << ',' << cell(jaky_k0(unit.phi_peak_deg))
        << ',' << rp.z_lo_m
        << ',' << rp.z_hi_m << '\n';
      regions.push_back({{"name", fill.name},
                         {"unit", scene.spec.units[fill.unit].label},
                         {"soil_unit_id", unit.soil_unit_id ? json(*unit.soil_unit_id) : json(nullptr)},
                         {"particles", rp.particles},
                         {"porosity", rp.porosity},
                         {"library_porosity", number_or_null(library_porosity)},
                         {"phi_peak_deg", number_or_null(unit.phi_peak_deg)},
                         {"jaky_K0", number_or_null(jaky_k0(unit.phi_peak_deg))}});
    }
    f.commit();
  }
  const std::vector<assembly::Rev> axis = assembly::axis_revs(scene.rev_radius_m, scene.rev_height_m, bulk.surface_height_m);
  const std::vector<assembly::Rev> grid = assembly::grid_revs(c, scene.grid, bulk.surface_height_m);
  const json axis_rows = write_rev_rows("revs.csv", assembly::rev_stresses(axis, s, moments, c), s, region_of_species,
                                        scene, overburden, bulk.surface_height_m, unit_weight, out);
  const json grid_rows = write_rev_rows("grid.csv", assembly::rev_stresses(grid, s, moments, c), s, region_of_species,
                                        scene, overburden, bulk.surface_height_m, unit_weight, out);
  write_body_vtk("body.vtk", s, region_of_species, moments, porosity, out);
  return {{"particles", s.particles.size()},
          {"surface_height_m", bulk.surface_height_m},
          {"total_volume_m3", bulk.total_m3},
          {"solid_volume_m3", bulk.solid_m3},
          {"void_volume_m3", bulk.void_m3},
          {"porosity", bulk.porosity},
          {"unit_weight_N_m3", unit_weight},
          {"regions", regions},
          {"revs", axis_rows},
          {"grid", grid_rows}};
}

}  // namespace soilunit
