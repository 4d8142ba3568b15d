// Fault injection for the durability tests (issue 23): named points in a
// campaign where the process can be made to die as `kill -9` would kill it,
// so a test can check that whatever was stored is whole and that a rerun
// ends in the library an uninterrupted run leaves.
//
// SOILUNIT_FAULT_AT=NAME kills the process the first time it reaches point
// NAME; NAME:K the K-th time (K from 1). With SOILUNIT_FAULT_THROWS=1 the
// point throws std::runtime_error instead (a computation that fails rather
// than a process that dies). Unset (always, outside the tests) each point
// costs one comparison; set, the process says so on stderr at its first
// point. The points, in the order `calibrate` reaches them:
//   campaign-opened            after the campaign row's transaction, no lock yet
//   lock-taken                 after the lock row's transaction
//   evaluation-computed        an evaluation's result in memory, not yet stored
//   evaluation-transaction     inside its INSERT's transaction, before COMMIT
//   evaluation-stored          after that COMMIT
//   unit-computed              the verification done, the unit not yet stored
//   unit-transaction           inside the unit's transaction (unit, curves,
//                              status), before COMMIT
//   unit-stored                after that COMMIT, the lock not yet released
// and, reached only by a worker rank of an MPI campaign (not in kFaultPoints):
//   worker-job                 a job received from rank 0, not yet computed
#pragma once

namespace soilunit::library {

/// The names above, in that order (for the tests that visit every point).
extern const char* const kFaultPoints[];
extern const int kFaultPointCount;

/// Dies by SIGKILL here if SOILUNIT_FAULT_AT names this point (and count),
/// or throws std::runtime_error under SOILUNIT_FAULT_THROWS=1.
void fault_point(const char* name);

}  // namespace soilunit::library
