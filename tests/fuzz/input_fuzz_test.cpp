// The input readers under a short fuzz corpus (label unit): 200 mutants of
// each of 11 seed files (tests/fuzz/input_fuzz.hpp). The longer run is
// input_fuzz_validation_test.cpp; BENCHMARKS.md, "Reliability", has the counts.
#include <gtest/gtest.h>

#include <iostream>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "command_line_fuzz.hpp"
#include "input_fuzz.hpp"

namespace soilunit {
namespace {

TEST(InputFuzz, EveryMutantIsAcceptedOrRefusedByName) {
  // 5 s a reader: the slowest accepted mutants generate a few million lattice
  // sites; a reader that spins (random insertion past jamming) takes minutes.
  const fuzz::FuzzTally t = fuzz::fuzz_input_readers(200, 1, 5.0);
  std::cout << "inputs " << t.inputs << ", accepted " << t.accepted << ", refused " << t.refused << ", findings "
            << t.findings.size() << "\n";
  for (const std::string& f : t.findings) ADD_FAILURE() << f;
  EXPECT_EQ(t.inputs, 2200u);
  // A mutator that only broke the JSON would test the JSON parser alone.
  EXPECT_GT(t.accepted, 100u);
  EXPECT_GT(t.refused, 1000u);
}

TEST(CommandLineFuzz, EveryCommandLineExitsWithADocumentedCode) {
  // 250 lines: enough that more than ten get past the parser to a command's
  // real work (the vocabulary now holds suggest and fullsize, which always
  // refuse on the report's rows).
  const fuzz::CommandTally t = fuzz::fuzz_command_lines_on_a_small_library(250, 1);
  for (const std::string& f : t.findings) ADD_FAILURE() << f;
  EXPECT_GT(t.succeeded, 10u);
  EXPECT_GT(t.refused, 50u);
}

}  // namespace
}  // namespace soilunit
