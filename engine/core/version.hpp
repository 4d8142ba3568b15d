// The build's version and git commit, for provenance in every result file and
// library row. Defined in one translation unit so a new commit recompiles one
// file, not the project.
#pragma once

namespace soilunit {

const char* version();     ///< e.g. "0.1.0"
const char* git_commit();  ///< short hash at build time, "-dirty" if uncommitted changes, or "unknown"

}  // namespace soilunit
