#pragma once
// The five test cases of the paper's section 4, built from its descriptions.
// The paper did not publish its data: these are tpsmooth's own paths, made to
// match what the paper says of each case (length, maximum curvature, kind of
// feature), so only percentages compare with the paper's tables, and roughly.
// docs/cases.md describes each generator.

#include <string>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::cases {

struct TestCase {
    std::string file_name;    // e.g. "case1-simple.json"
    std::string title;        // the paper's row label, e.g. "Test Case 1: Simple"
    std::string description;  // what it is built to resemble
    BSpline path;             // cubic, 2-D, mm
};

// All five, in the paper's order. Deterministic (no randomness): every run
// gives the same bits.
std::vector<TestCase> paper_cases();

}  // namespace tpsmooth::cases
