#include "fault_points.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace soilunit::library {

const char* const kFaultPoints[] = {"campaign-opened",   "lock-taken",        "evaluation-computed",
                                    "evaluation-transaction", "evaluation-stored", "unit-computed",
                                    "unit-transaction",  "unit-stored"};
const int kFaultPointCount = int(sizeof kFaultPoints / sizeof kFaultPoints[0]);

namespace {

struct FaultSetting {
  std::string name;  // empty: no fault
  long hit = 1;      // the K-th visit dies
  bool throws = false;  // SOILUNIT_FAULT_THROWS=1: throw instead of dying
  std::atomic<long> seen{0};  // an MPI campaign's rank 0 stores from several threads
};

FaultSetting& setting() {
  static FaultSetting s;
  static const bool read = [] {
    FaultSetting& f = s;
    if (const char* v = std::getenv("SOILUNIT_FAULT_AT")) {
      const std::string text = v;
      const std::size_t colon = text.find(':');
      f.name = text.substr(0, colon);
      if (colon != std::string::npos) f.hit = std::strtol(text.c_str() + colon + 1, nullptr, 10);
      bool known = false;
      for (int k = 0; k < kFaultPointCount; ++k) known = known || f.name == kFaultPoints[k];
      known = known || f.name == "worker-job";  // an MPI campaign's worker rank only
      // Armed by mistake or misspelt, it must not pass unnoticed.
      if (!known || f.hit < 1)
        std::fprintf(stderr, "soilunit: SOILUNIT_FAULT_AT=%s names no fault point and visit (NAME or NAME:K, K >= 1); "
                             "ignored\n", v);
      const char* throws = std::getenv("SOILUNIT_FAULT_THROWS");
      f.throws = throws && std::strcmp(throws, "1") == 0;
      if (known && f.hit >= 1)
        std::fprintf(stderr, "soilunit: fault injection armed: %s at %s, visit %ld\n",
                     f.throws ? "an exception" : "SIGKILL", f.name.c_str(), f.hit);
      if (!known || f.hit < 1) f.name.clear();
    }
    return true;
  }();
  (void)read;
  return s;
}

}  // namespace

void fault_point(const char* name) {
  FaultSetting& f = setting();
  if (f.name.empty() || f.name != name) return;
  const long visit = ++f.seen;
  if (visit != f.hit) return;
  if (f.throws)
    throw std::runtime_error("fault injection: an exception at " + std::string(name) + " (visit " +
                             std::to_string(visit) + ")");
  std::fprintf(stderr, "soilunit: fault injection: killed at %s (visit %ld)\n", name, visit);
  std::fflush(nullptr);
  std::raise(SIGKILL);  // as kill -9: no destructor, no rollback, no cleanup
}

}  // namespace soilunit::library
