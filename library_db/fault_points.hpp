// Fault injection for the durability tests (issue 23): named points in a
// campaign where the process can be made to die as `kill -9` would kill it,
// so a test can check that whatever was stored is whole and that a rerun
// ends in the library an uninterrupted run leaves.
//
// SOILUNIT_FAULT_AT=NAME kills the process the first time it reaches point
// NAME; NAME:K the K-th time. Unset (always, outside the tests) each point
// costs one comparison. The points, in the order a campaign reaches them:
//   campaign-opened            after the campaign row's transaction
//   lock-taken                 after the campaign's lock is taken
//   evaluation-computed        an evaluation's result in memory, not yet stored
//   evaluation-transaction     inside its INSERT's transaction, before COMMIT
//   evaluation-stored          after that COMMIT
//   unit-computed              the verification done, the unit not yet stored
//   unit-transaction           inside the unit's transaction (unit, curves,
//                              status), before COMMIT
//   unit-stored                after that COMMIT, the lock not yet released
#pragma once

namespace soilunit::library {

/// The names above, in that order (for the tests that visit every point).
extern const char* const kFaultPoints[];
extern const int kFaultPointCount;

/// Dies by SIGKILL here if SOILUNIT_FAULT_AT names this point (and count).
void fault_point(const char* name);

}  // namespace soilunit::library
