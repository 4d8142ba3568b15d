// One check for the bad-input tests: the call must throw an InputError
// whose message holds every given piece (the file, the key's path, the
// value, what is allowed).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace soilunit::test {

inline void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& pieces) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& piece : pieces)
      EXPECT_NE(what.find(piece), std::string::npos) << "\"" << piece << "\" missing from: " << what;
  }
}

}  // namespace soilunit::test
