// Wall-clock time of a stage, for the reports (never for control: results
// must not depend on how fast the machine is).
#pragma once

#include <chrono>

namespace soilunit {

using steady_clock = std::chrono::steady_clock;

/// Seconds since `start` on the steady clock.
inline double seconds_since(steady_clock::time_point start) {
  return std::chrono::duration<double>(steady_clock::now() - start).count();
}

}  // namespace soilunit
