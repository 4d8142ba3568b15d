// Errors raised at the boundary of the engine (bad input, unstable settings).
//
// Bad input is reported once, where it enters, as an InputError that names the
// file, the JSON path of the key, the offending value and what is allowed.
// Nothing inside the time loop throws for input reasons.
#pragma once

#include <stdexcept>
#include <string>

namespace soilunit {

class InputError : public std::runtime_error {
 public:
  /// file: where the input came from ("" for programmatic input); path: JSON
  /// pointer of the key ("/species/0/poisson_ratio"); message: what is wrong
  /// and what is allowed, with the value.
  InputError(std::string file, std::string path, const std::string& message)
      : std::runtime_error(format(file, path, message)),
        file_(std::move(file)),
        path_(std::move(path)),
        message_(message) {}

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, const std::string& path,
                            const std::string& message) {
    std::string out = file.empty() ? std::string("input") : file;
    if (!path.empty()) out += ": " + path;
    return out + ": " + message;
  }
  std::string file_;
  std::string path_;
  std::string message_;
};

/// A run that became numerically unstable (NaN/Inf, runaway particle).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace soilunit
