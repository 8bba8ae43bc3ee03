#pragma once
// A located error in the words the command line prints it: "WHERE: error: MESSAGE".
#include <string>

#include "tpsmooth/error.hpp"

namespace tpsmooth::test {

inline std::string located(const tpsmooth::Error& e) { return e.where() + ": error: " + e.what(); }

}  // namespace tpsmooth::test
