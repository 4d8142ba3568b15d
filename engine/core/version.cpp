#include "core/version.hpp"

#include "git_commit.inc"  // generated at build time: #define SOILUNIT_GIT_COMMIT "..."

namespace soilunit {

const char* version() { return SOILUNIT_VERSION; }
const char* git_commit() { return SOILUNIT_GIT_COMMIT; }

}  // namespace soilunit
