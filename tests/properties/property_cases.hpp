#pragma once
// Case counts of the property suite: every property runs
// a fixed, seeded number of cases, counts the ones it checked, and records
// the count (gtest XML property "cases", and a "[cases]" line on stdout).
//
// Sizes: the plain Release suite runs `planned` cases per property, at least
// 10^4 in total (PropertySuite.PlansAtLeastTenThousandCases). Under
// AddressSanitizer (make test-sanitize) every count is divided by 10 so the
// suite stays within CI's time; TPSMOOTH_PROPERTY_SCALE=<factor> in the
// environment multiplies the counts (for example 10 for a long local run).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace tpsmooth::test {

// Unscaled case counts of each property; their sum is the suite's total.
namespace planned {
inline constexpr int smooth_band = 720;  // 2 methods x 9 tolerances x 2 dimensions x 20
inline constexpr int planner = 400;
inline constexpr int json_round_trip = 4000;
inline constexpr int csv_round_trip = 2000;
inline constexpr int dxf_round_trip = 1000;
inline constexpr int gcode_round_trip = 1500;  // 500 per style: auto, g5.2, g1
inline constexpr int degenerate_library = 480;  // 6 kinds x 40 x 2 methods
inline constexpr int total = smooth_band + planner + json_round_trip + csv_round_trip +
                             dxf_round_trip + gcode_round_trip + degenerate_library;
}  // namespace planned

inline double property_scale() {
    double scale = 1.0;
#if defined(__SANITIZE_ADDRESS__)
    scale = 0.1;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    scale = 0.1;
#endif
#endif
    if (const char* env = std::getenv("TPSMOOTH_PROPERTY_SCALE")) scale = std::atof(env);
    return scale;
}

// The number of cases to run for a property planned at `n` (at least one).
inline int cases_for(int n) { return std::max(1, static_cast<int>(n * property_scale())); }

// Counts the cases a property checked; records the count when it goes out of scope.
class CaseCounter {
public:
    explicit CaseCounter(std::string name) : name_(std::move(name)) {}
    CaseCounter(const CaseCounter&) = delete;
    CaseCounter& operator=(const CaseCounter&) = delete;
    ~CaseCounter() {
        ::testing::Test::RecordProperty("cases", count_);
        std::printf("[cases] %s: %d\n", name_.c_str(), count_);
    }
    void operator++() { ++count_; }
    int count() const { return count_; }

private:
    std::string name_;
    int count_ = 0;
};

}  // namespace tpsmooth::test
