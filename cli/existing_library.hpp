// The library a reading command (query, show, export, crosscheck) opens:
// it must exist. Opening a missing file would create an empty library
// under a mistyped name and answer "0 soil units" as if that were true.
#pragma once

#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "library.hpp"

namespace soilunit {

inline library::Library existing_library(const std::string& db) {
  if (!std::filesystem::exists(db))
    throw InputError(db, "--db", "no library here; `calibrate` or `import-reference` creates one (--db names it, "
                                 "default soilunit.db)");
  if (std::filesystem::is_directory(db)) throw InputError(db, "--db", "is a directory, not a library file");
  return library::Library(db);
}

}  // namespace soilunit
