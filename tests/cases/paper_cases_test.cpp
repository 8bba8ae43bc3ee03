// The five test cases: built as documented (docs/cases.md), committed files
// in sync with the generator, and the paper's experiment on them: every
// tolerance stays in the band (certified) and lowers the average curvature.
#include <gtest/gtest.h>

#include <filesystem>

#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/cases/paper_cases.hpp"
#include "tpsmooth/cases/paper_tables.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/io/format.hpp"
#include "tpsmooth/smooth/smooth.hpp"

using namespace tpsmooth;

TEST(PaperCases, MatchThePapersDescriptions) {
    const auto cs = cases::paper_cases();
    ASSERT_EQ(cs.size(), 5u);
    // Section 4: maximum curvatures 0.175, 9 and 28 /mm; lengths 376 and 210 mm
    // (ours run a little longer: the tuned features add length).
    EXPECT_NEAR(curvature_stats(cs[0].path).maximum, 0.175, 0.175 * 0.01);
    EXPECT_NEAR(curvature_stats(cs[1].path).maximum, 9.0, 9.0 * 0.01);
    EXPECT_NEAR(arc_length(cs[1].path), 376.0, 376.0 * 0.02);
    EXPECT_NEAR(curvature_stats(cs[2].path).maximum, 28.0, 28.0 * 0.01);
    EXPECT_NEAR(arc_length(cs[2].path), 210.0, 210.0 * 0.10);
    // Case 5: 41 control points; the spline deviates from the line y = 0 by up to 0.4 mm.
    EXPECT_EQ(cs[4].path.size(), 41u);
    double dev = 0.0;
    for (int i = 0; i <= 4000; ++i) dev = std::max(dev, std::abs(cs[4].path.eval(cs[4].path.t_max() * i / 4000.0).y()));
    EXPECT_NEAR(dev, 0.4, 0.02);
    for (const auto& c : cs) {
        EXPECT_EQ(c.path.degree(), 3) << c.title;  // cubic, like the paper's
        EXPECT_TRUE(cases::paper_row(c.title, 0.0).has_value()) << c.title;
    }
}

TEST(PaperCases, CommittedExamplesAreTheGeneratorsOutput) {
    for (const auto& c : cases::paper_cases()) {
        const std::string path = std::string(TPSMOOTH_SOURCE_DIR) + "/examples/cases/" + c.file_name;
        ASSERT_TRUE(std::filesystem::exists(path)) << path << ": run `tpsmooth cases examples/cases`";
        const io::Program p = io::read_program(path, io::Format::json);
        ASSERT_EQ(p.passes.size(), 1u);
        EXPECT_EQ(p.passes[0].path.knots(), c.path.knots()) << c.file_name;
        EXPECT_EQ(p.passes[0].path.control_points(), c.path.control_points()) << c.file_name;
    }
}

TEST(PaperCases, PaperMethodStaysInTheBandAndLowersCurvatureAtEveryTolerance) {
    for (const auto& c : cases::paper_cases()) {
        const double before = curvature_stats(c.path).average;
        for (double R : {0.025, 0.125, 0.25}) {
            SCOPED_TRACE(c.title + " R=" + std::to_string(R));
            smooth::SmoothOptions o;
            o.tolerance = R;
            const auto r = smooth::smooth_path(c.path, smooth::Method::paper, o);
            EXPECT_LE(r.deviation_certified, R);
            EXPECT_FALSE(r.reverted);
            EXPECT_LT(curvature_stats(r.path).average, before);
            // An independent dense check of the same-parameter distance.
            double worst = 0.0;
            for (int i = 0; i <= 20000; ++i) {
                const double t = c.path.t_min() + (c.path.t_max() - c.path.t_min()) * i / 20000.0;
                worst = std::max(worst, (r.path.eval(t) - c.path.eval(t)).norm());
            }
            EXPECT_LE(worst, R);
        }
    }
}
