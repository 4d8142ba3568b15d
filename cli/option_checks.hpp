// Checks on command-line values that CLI11's own validators let through:
// "nan" and "inf" pass its ranges (every comparison with NaN is false), and
// an integer past int64 is saturated, not refused. Both are bad input (exit 2).
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace soilunit {

/// A finite number: "nan", "inf" and overflowing values are refused.
inline const CLI::Validator kFinite(
    [](std::string& value) -> std::string {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0') return "\"" + value + "\" is not a number";
      if (!std::isfinite(v) || errno == ERANGE) return "\"" + value + "\" is not a finite number";
      return "";
    },
    "FINITE");

/// A row ID: a whole number from 1 that fits a 64-bit integer.
inline const CLI::Validator kRowId(
    [](std::string& value) -> std::string {
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(value.c_str(), &end, 10);
      if (end == value.c_str() || *end != '\0') return "\"" + value + "\" is not a whole number";
      if (errno == ERANGE || v < 1) return "\"" + value + "\" is not a row ID (1 to 9223372036854775807)";
      return "";
    },
    "ID");

}  // namespace soilunit
