// Scene files: one JSON document -> the immutable model, the initial state and
// the run and output settings (schema, units, defaults and ranges in
// configs/README.md).
//
// All input checking happens here, once, at the boundary: every key is known
// (unknown ones are rejected with their JSON pointer), every value is range
// checked, and every failure is an InputError naming the file, the key path,
// the offending value and what is allowed. The one check left to the engine is
// the time step against the critical step, which needs the derived pair table:
// Simulation's constructor makes it and names model.source, the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "step/simulation.hpp"

namespace soilunit {

/// How long to run: exactly one of the two is set by a scene file.
struct RunSettings {
  double duration_s = 0.0;  ///< > 0: run for this much simulated time
  std::uint64_t steps = 0;  ///< used when duration_s == 0

  /// Steps to take with time step dt_s: `steps`, or duration_s / dt_s rounded up.
  std::uint64_t steps_for(double dt_s) const;
};

struct OutputSettings {
  std::uint64_t csv_every_steps = 100;  ///< a time-series row every this many steps, >= 1
  bool csv = true;                      ///< write the time series at all
  bool vtk = true;                      ///< write particle snapshots at all
  /// A snapshot every this many steps; 0: only the initial and the final state.
  std::uint64_t vtk_every_steps = 0;
};

struct Scene {
  SimModel model;
  SimState state;
  RunSettings run;
  OutputSettings output;
};

/// Reads and validates a scene file. Particle files named in it are resolved
/// relative to the scene file's folder. The file name, as given, becomes
/// model.source and the prefix of every error message.
Scene load_scene(const std::filesystem::path& path);

/// Same, from text already in memory. source names it in error messages;
/// base_dir resolves relative particle-file paths.
Scene parse_scene(const std::string& json_text, const std::string& source,
                  const std::filesystem::path& base_dir);

}  // namespace soilunit
