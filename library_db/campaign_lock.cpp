#include "campaign_lock.hpp"

#include "fault_points.hpp"

namespace soilunit::library {

CampaignLock::CampaignLock(Library& lib, std::int64_t campaign_id, bool break_lock)
    : lib_(lib), campaign_id_(campaign_id), me_(this_process()) {
  owns_ = lib_.take_campaign_lock(campaign_id_, me_, break_lock, &taken_over_);
  if (owns_) fault_point("lock-taken");
}

CampaignLock::~CampaignLock() {
  if (!owns_) return;
  try {
    lib_.release_campaign_lock(campaign_id_, me_);
  } catch (const LibraryError&) {
    // A lock left behind is taken over by the next runner (its owner is gone).
  }
}

}  // namespace soilunit::library
