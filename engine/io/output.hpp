// Result files of a run: a CSV time series of global quantities and legacy
// ASCII VTK snapshots of the particles (POLYDATA, opens in ParaView).
//
// Every file is written as "name.tmp-<pid>" and renamed to "name" once it is
// complete, so a run that fails or is killed never leaves a half-written file
// under the final name. Numbers are written as the shortest text that reads
// back to the same double, so files from two runs compare exactly.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "step/simulation.hpp"

namespace soilunit {

/// A result file could not be written (disk full, no permission).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file written under "path.tmp-<pid>" and renamed to "path" by commit();
/// removed by the destructor if never committed. What is at the path is
/// never replaced by anything but a regular file: a symlink is followed (its
/// target is written, the link kept), a device or FIFO (/dev/stdout) is
/// written in place, a directory is refused (OutputError).
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, checks that every write succeeded, and renames into place.
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;  ///< empty when writing in place
  std::ofstream out_;
  bool committed_ = false;
};

/// Time series, one row per sample:
///   step, time_s, kinetic_energy_J, kinetic_translational_J, kinetic_rotational_J,
///   contacts (touching particle pairs), wall_contacts, coordination,
///   per wall <name>_force_{x,y,z}_N, <name>_compressive_force_N,
///   <name>_point_{x,y,z}_m (and <name>_radius_m for a cylinder), then rebuilds.
class SeriesCsvWriter {
 public:
  /// Writes the header; the columns follow model.walls.
  SeriesCsvWriter(const std::filesystem::path& path, const SimModel& model);

  void write_row(const SimState& state);
  std::size_t rows() const { return rows_; }
  /// Completes the file (renames it into place).
  void finish() { file_.commit(); }

 private:
  AtomicFile file_;
  std::vector<WallShape> wall_shapes_;  ///< decides the radius column per wall
  std::size_t rows_ = 0;
};

/// One particle snapshot as legacy VTK POLYDATA: POINTS and one vertex per
/// sphere, POINT_DATA scalars radius_m, species, id, contacts and vectors
/// velocity_m_s, angular_velocity_rad_s; field data TIME and STEP. Particles
/// are written in id order, so the k-th point of every snapshot is the same
/// sphere. velocity_m_s is relative to the cell's affine flow (the absolute
/// velocity unless the domain deforms).
void write_vtk_snapshot(const std::filesystem::path& path, const SimState& state);

}  // namespace soilunit
