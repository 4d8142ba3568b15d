#include "core/version.hpp"

namespace soilunit {

const char* version() { return SOILUNIT_VERSION; }
const char* git_commit() { return SOILUNIT_GIT_COMMIT; }

}  // namespace soilunit
