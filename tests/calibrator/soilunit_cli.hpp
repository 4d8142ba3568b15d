// Runs the soilunit binary from a test: its exit code and everything it
// printed (stdout and stderr), through a log file.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace soilunit::test {

/// `soilunit ARGS` on one thread, with `env` ("NAME=value ...") before it;
/// -1 if it did not exit (killed by a signal).
inline std::pair<int, std::string> soilunit_cli(const std::string& args, const std::filesystem::path& log,
                                                const std::string& env = "") {
  const int status = std::system(("OMP_NUM_THREADS=1 " + env + " \"" + std::string(SOILUNIT_BINARY) + "\" " + args +
                                  " > \"" + log.string() + "\" 2>&1")
                                     .c_str());
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

}  // namespace soilunit::test
