// The campaign lock held for a scope: taken on construction (CampaignBusy if
// another live process holds it), released on destruction, also when an
// exception unwinds. A process killed while holding it leaves the row; the
// next runner on that host finds the owner provably gone and takes it over.
// Nested scopes in one process share the outer scope's lock.
#pragma once

#include <cstdint>
#include <optional>

#include "library.hpp"
#include "process_identity.hpp"

namespace soilunit::library {

class CampaignLock {
 public:
  CampaignLock(Library& lib, std::int64_t campaign_id, bool break_lock = false);
  ~CampaignLock();
  CampaignLock(const CampaignLock&) = delete;
  CampaignLock& operator=(const CampaignLock&) = delete;

  /// The owner whose stale lock this one replaced, if any.
  const std::optional<ProcessIdentity>& taken_over() const { return taken_over_; }

 private:
  Library& lib_;
  std::int64_t campaign_id_;
  ProcessIdentity me_;
  bool owns_ = false;  ///< false in a nested scope: the outer one releases
  std::optional<ProcessIdentity> taken_over_;
};

}  // namespace soilunit::library
