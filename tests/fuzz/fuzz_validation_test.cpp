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
  const fuzz::CommandTally t = fuzz::fuzz_command_lines_on_a_small_library(1500, 20261218);
  for (const std::string& f : t.findings) ADD_FAILURE() << f;
  EXPECT_EQ(t.runs, 1500u);
}

}  // namespace
}  // namespace soilunit
