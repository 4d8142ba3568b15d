// Command lines assembled at random from soilunit's reading commands, their
// options and hostile values, run against a small library (the report's
// table). Each must exit 0 or a documented refusal (2 bad input, 4 an
// output that cannot be written, 5 a library that is not one, 8 a library
// that cannot answer), with a message on a refusal; exit 1, any other
// code or a signal is a finding. Deterministic for a seed.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace soilunit::fuzz {

struct CommandTally {
  std::size_t runs = 0, succeeded = 0, refused = 0;
  std::vector<std::string> findings;
};

/// `s` as one shell word.
inline std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline CommandTally fuzz_command_lines(const std::filesystem::path& dir, std::size_t runs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  // suggest and fullsize read the library first: on the report's rows (no
  // campaign) they refuse before any simulation.
  const std::vector<std::string> commands = {"query", "show",    "export",   "import-reference",
                                             "suggest", "fullsize", "bogus", ""};
  const std::vector<std::string> options = {"--db",       "--state",   "--psd",      "--source",   "--phi-min",
                                            "--phi-max",  "--drel-min", "--drel-max", "--verified", "--json",
                                            "--format",   "--out",     "--deck",     "--seed",     "--file",
                                            "--near",     "--phi-peak", "--drel",     "--phi-tolerance",
                                            "--particles", "--seeds",  "--help",     "--unknown",  "-x",  "--"};
  const std::vector<std::string> values = {
      "lib.db",  "missing.db", "notes.txt", ".",       "",        "nan",    "inf",      "-inf",    "1e999",
      "-1",      "0",          "1",         "3",       "99999999999999999999", "abc", "loose", "mono",
      "binary",  "report",     "soilunit",  "lammps",  "csv",     "json",   "markdown", "lsdyna",  "liggghts",
      "triaxial", "specimen",  "out.txt",   "/dev/null", "a b",   "'",      "\\",       "--db",    std::string(300, 'z'),
      "33,45",   "33",        "1,nan"};
  CommandTally t;
  for (std::size_t k = 0; k < runs; ++k) {
    std::string line = commands[pick(commands.size())];
    const std::size_t n = pick(5);
    for (std::size_t i = 0; i < n; ++i) {
      if (pick(3) == 0) line += " " + quoted(values[pick(values.size())]);  // a positional
      line += " " + options[pick(options.size())];
      if (pick(4) != 0) line += " " + quoted(values[pick(values.size())]);
    }
    if (line.find("--db") == std::string::npos && pick(2) == 0) line += " --db lib.db";
    // Writes stay in the scratch folder: the library and out.txt.
    const std::string command =
        "cd '" + dir.string() + "' && timeout 60 '" + SOILUNIT_BINARY + "' " + line + " > run.out 2> run.err";
    const int status = std::system(command.c_str());
    ++t.runs;
    std::ifstream err(dir / "run.err");
    std::stringstream e;
    e << err.rdbuf();
    std::string finding;
    if (!WIFEXITED(status)) {
      finding = "killed by a signal";
    } else if (WEXITSTATUS(status) == 0) {
      ++t.succeeded;
    } else if (WEXITSTATUS(status) == 2 || WEXITSTATUS(status) == 4 || WEXITSTATUS(status) == 5 ||
               WEXITSTATUS(status) == 8) {  // 8: the library cannot answer (suggest)
      ++t.refused;
      if (e.str().empty()) finding = "refused without a message";
    } else {
      finding = "exit " + std::to_string(WEXITSTATUS(status)) + ": " + e.str().substr(0, 300);
    }
    if (!finding.empty() && t.findings.size() < 20) t.findings.push_back("soilunit " + line + ": " + finding);
  }
  return t;
}

/// fuzz_command_lines in a fresh scratch folder holding the report's table
/// as lib.db and a text file that is not a library; prints the counts.
inline CommandTally fuzz_command_lines_on_a_small_library(std::size_t runs, std::uint64_t seed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("soilunit_cli_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  CommandTally t;
  const std::string setup = "cd '" + dir.string() + "' && '" + SOILUNIT_BINARY + "' import-reference --db lib.db > /dev/null";
  if (std::system(setup.c_str()) != 0) {
    t.findings.push_back("import-reference failed: no library to fuzz against");
    return t;
  }
  std::ofstream(dir / "notes.txt") << "not a library";
  t = fuzz_command_lines(dir, runs, seed);
  std::printf("command lines %zu, succeeded %zu, refused %zu, findings %zu\n", t.runs, t.succeeded, t.refused,
              t.findings.size());
  fs::remove_all(dir);
  return t;
}

}  // namespace soilunit::fuzz
