// Inputs the property suite found that once broke an invariant, kept as
// plain regression tests (tests/data/regress/).
#include <gtest/gtest.h>

#include <chrono>

#include "properties/band_check.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/io/json.hpp"

namespace {

tpsmooth::BSpline regress_spline(const std::string& name) {
    const std::string path = std::string(TPSMOOTH_TEST_DATA) + "/regress/" + name;
    return tpsmooth::io::read_json(tpsmooth::test::slurp(path), path).passes.at(0).path;
}

}  // namespace

// PropertySmoothBand case (optimal, R = 1 mm, 2-D, cell case 30): the barrier
// loop of the optimal method's curvature stage called a solver that took no
// Newton step, forever (over 120 s of CPU before it was stopped). It now ends
// within the band in well under a second.
TEST(PropertyRegression, OptimalBarrierWithoutProgressEnds) {
    const tpsmooth::BSpline s = regress_spline("optimal-barrier-no-progress.json");
    const auto start = std::chrono::steady_clock::now();
    tpsmooth::test::expect_in_band(s, tpsmooth::smooth::Method::optimal, 1.0);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}
