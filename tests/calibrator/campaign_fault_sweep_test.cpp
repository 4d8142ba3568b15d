// The fault sweep at later visits (label validation, issue 23): each
// evaluation point killed in the strength stage, after the five packings
// (the unit label's sweep kills each point at its first visit), each run
// three times: killed, resumed, and once more, which must add nothing.
#include <gtest/gtest.h>

#include <string>

#include "campaign_durability_fixture.hpp"

namespace soilunit {
namespace {

TEST_F(CampaignDurability, KillsInTheStrengthStageResumeToTheUninterruptedLibrary) {
  run_whole();
  ASSERT_GE(whole_.size(), 8u);
  int k = 0;
  for (const char* point : {"evaluation-computed", "evaluation-transaction", "evaluation-stored"})
    for (int visit : {6, 8})
      kill_and_rerun(std::string(point) + ":" + std::to_string(visit), "late" + std::to_string(k++) + ".db", true);
}

}  // namespace
}  // namespace soilunit
