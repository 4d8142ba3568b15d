#include "io/output.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <numeric>
#include <string>
#include <system_error>

#include "measure/measure.hpp"

namespace soilunit {
namespace {

/// Shortest round-trip text of a double (exact, and the same on every run).
void put(std::ostream& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.write(buffer, result.ptr - buffer);
}

void put_vec3(std::ostream& out, double x, double y, double z) {
  put(out, x);
  out << ' ';
  put(out, y);
  out << ' ';
  put(out, z);
  out << '\n';
}

}  // namespace

// ---------------------------------------------------------------------------

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path given = path_;
  // Follow links (a chain too, up to 40) to what they name, existing or not:
  // the link stays, its target is written.
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(path_, error)); ++hops) {
    const fs::path target = fs::read_symlink(path_, error);
    if (error) throw OutputError("cannot read the link " + given.string() + ": " + error.message());
    path_ = target.is_absolute() ? target : path_.parent_path() / target;
  }
  const fs::file_status status = fs::status(path_, error);
  if (fs::is_directory(status))
    throw OutputError("cannot write " + given.string() + ": it is a directory (give a file name)");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    // A device or FIFO: write into it, as any Unix tool would; renaming a
    // file over it would replace the node.
    out_.open(path_, std::ios::binary);
    if (!out_) throw OutputError("cannot open " + given.string() + " for writing");
    return;
  }
  temporary_ = path_;
  temporary_ += ".tmp-" + std::to_string(::getpid());
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw OutputError("cannot create " + temporary_.string());
}

AtomicFile::~AtomicFile() {
  if (committed_ || temporary_.empty()) return;
  out_.close();
  std::error_code ignored;  // a destructor must not throw; the run is failing anyway
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::commit() {
  out_.flush();
  out_.close();
  if (!out_) throw OutputError("cannot write " + (temporary_.empty() ? path_ : temporary_).string() + " (disk full?)");
  if (temporary_.empty()) {
    committed_ = true;
    return;
  }
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error)
    throw OutputError("cannot rename " + temporary_.string() + " to " + path_.string() + ": " + error.message());
  committed_ = true;
}

// ---------------------------------------------------------------------------

SeriesCsvWriter::SeriesCsvWriter(const std::filesystem::path& path, const SimModel& model) : file_(path) {
  std::ostream& out = file_.stream();
  out << "step,time_s,kinetic_energy_J,kinetic_translational_J,kinetic_rotational_J,contacts,wall_contacts,"
         "coordination";
  for (const WallSpec& wall : model.walls) {
    const std::string& n = wall.name;
    out << ',' << n << "_force_x_N," << n << "_force_y_N," << n << "_force_z_N," << n << "_compressive_force_N,"
        << n << "_point_x_m," << n << "_point_y_m," << n << "_point_z_m";
    if (wall.shape == WallShape::kCylinder) out << ',' << n << "_radius_m";
    wall_shapes_.push_back(wall.shape);
  }
  out << ",rebuilds\n";
}

void SeriesCsvWriter::write_row(const SimState& state) {
  std::ostream& out = file_.stream();
  const EnergyReport energy = kinetic_energy(state);
  const auto& touching = state.wall_contacts.touching;
  const auto wall_contacts = std::count(touching.begin(), touching.end(), std::uint8_t{1});
  out << state.step << ',';
  put(out, state.time_s);
  for (double e : {energy.total_kinetic_J(), energy.translational_J, energy.rotational_J}) {
    out << ',';
    put(out, e);
  }
  out << ',' << touching_pairs(state) << ',' << wall_contacts << ',';
  put(out, coordination_number(state));
  for (std::size_t w = 0; w < wall_shapes_.size(); ++w) {
    const WallState& wall = state.walls[w];
    for (double v : {wall.force_N.x(), wall.force_N.y(), wall.force_N.z(), wall.compressive_force_N,
                     wall.point_m.x(), wall.point_m.y(), wall.point_m.z()}) {
      out << ',';
      put(out, v);
    }
    if (wall_shapes_[w] == WallShape::kCylinder) {
      out << ',';
      put(out, wall.radius_m);
    }
  }
  out << ',' << state.rebuilds << '\n';
  ++rows_;
}

// ---------------------------------------------------------------------------

void write_vtk_snapshot(const std::filesystem::path& path, const SimState& state) {
  const ParticleArrays& p = state.particles;
  const std::size_t n = p.size();
  // The arrays are re-sorted in space at rebuilds; write in id order instead.
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), Index{0});
  std::sort(order.begin(), order.end(), [&p](Index a, Index b) { return p.id[a] < p.id[b]; });
  const std::vector<int> contacts = contacts_per_particle(state);

  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# vtk DataFile Version 3.0\n"
      << "soilunit particles step " << state.step << "\n"
      << "ASCII\nDATASET POLYDATA\n";
  out << "FIELD FieldData 2\nTIME 1 1 double\n";
  put(out, state.time_s);
  out << "\nSTEP 1 1 unsigned_long\n" << state.step << "\n";

  out << "POINTS " << n << " double\n";
  for (Index i : order) put_vec3(out, p.x[i], p.y[i], p.z[i]);
  // One vertex cell per point, so ParaView draws the points without a filter.
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t k = 0; k < n; ++k) out << "1 " << k << '\n';

  out << "POINT_DATA " << n << "\n";
  out << "SCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (Index i : order) {
    put(out, p.radius_m[i]);
    out << '\n';
  }
  out << "SCALARS species int 1\nLOOKUP_TABLE default\n";
  for (Index i : order) out << p.species[i] << '\n';
  out << "SCALARS id unsigned_int 1\nLOOKUP_TABLE default\n";
  for (Index i : order) out << p.id[i] << '\n';
  out << "SCALARS contacts int 1\nLOOKUP_TABLE default\n";
  for (Index i : order) out << contacts[i] << '\n';
  out << "VECTORS velocity_m_s double\n";
  for (Index i : order) put_vec3(out, p.vx[i], p.vy[i], p.vz[i]);
  out << "VECTORS angular_velocity_rad_s double\n";
  for (Index i : order) put_vec3(out, p.wx[i], p.wy[i], p.wz[i]);
  file.commit();
}

}  // namespace soilunit
