// Number formatting for what soilunit prints to people (the files it writes
// keep full precision): one printf-style helper for every command and log.
#pragma once

#include <cstdio>
#include <string>

namespace soilunit {

/// x printed with a printf format, four significant digits by default.
inline std::string brief(double x, const char* format = "%.4g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

/// "70kPa" for 70e3: the label of a per-stress output file.
inline std::string kpa_label(double pressure_Pa) { return brief(pressure_Pa / 1e3, "%g") + "kPa"; }

}  // namespace soilunit
