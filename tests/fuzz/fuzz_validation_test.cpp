// The longer fuzz runs (label validation): 5,000 mutants of each of the 11
// seed files and 1,500 command lines, from other seeds than the unit
// label's. BENCHMARKS.md, "Reliability", records the counts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "command_line_fuzz.hpp"
#include "input_fuzz.hpp"

namespace soilunit {
namespace {

TEST(InputFuzzLong, FiftyFiveThousandMutantsAreAcceptedOrRefusedByName) {
  const fuzz::FuzzTally t = fuzz::fuzz_input_readers(5000, 20261218, 5.0);
  std::cout << "inputs " << t.inputs << ", accepted " << t.accepted << ", refused " << t.refused << ", findings "
            << t.findings.size() << "\n";
  for (const std::string& f : t.findings) ADD_FAILURE() << f;
  EXPECT_EQ(t.inputs, 55000u);
}

TEST(CommandLineFuzzLong, FifteenHundredCommandLinesExitWithDocumentedCodes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("soilunit_cli_fuzz_long_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(std::system(("cd '" + dir.string() + "' && '" + SOILUNIT_BINARY + "' import-reference --db lib.db > /dev/null")
                            .c_str()),
            0);
  std::ofstream(dir / "notes.txt") << "not a library";
  const fuzz::CommandTally t = fuzz::fuzz_command_lines(dir, 1500, 20261218);
  std::cout << "command lines " << t.runs << ", succeeded " << t.succeeded << ", refused " << t.refused
            << ", findings " << t.findings.size() << "\n";
  for (const std::string& f : t.findings) ADD_FAILURE() << f;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace soilunit
