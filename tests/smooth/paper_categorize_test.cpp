// Categories of the paper's section 3.3: endpoints, ripple points, smooth
// groups with beginning, middle, apex and ending points (Fig. 10).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tpsmooth/smooth/paper.hpp"

using tpsmooth::Vec3;
using tpsmooth::smooth::categorize;
using tpsmooth::smooth::Category;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A polygon from (0, 0) with unit legs at the given angles (degrees): the
// turn at point i is angle[i] - angle[i-1], so every expected category below
// is read off the angle list by hand.
std::vector<Vec3> polygon_from_legs(const std::vector<double>& angles_deg) {
    std::vector<Vec3> pts{Vec3(0, 0, 0)};
    for (const double a : angles_deg) pts.push_back(pts.back() + Vec3(std::cos(a * kDeg), std::sin(a * kDeg), 0));
    return pts;
}

}  // namespace

TEST(PaperCategorize, SawToothIsAllRipplePoints) {
    // Given a zig-zag (Fig. 5, saw-tooth): legs (1,1), (1,-1), ... turn right,
    // left, right, left (cross z = -2, +2, -2, +2 by hand)
    const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0),
                                Vec3(3, 1, 0), Vec3(4, 0, 0), Vec3(5, 1, 0)};
    // When categorized
    const auto c = categorize(pts);
    // Then the ends are endpoints and every interior point a ripple point
    EXPECT_EQ(c.category, (std::vector<Category>{Category::endpoint, Category::ripple, Category::ripple,
                                                 Category::ripple, Category::ripple, Category::endpoint}));
    EXPECT_EQ(c.turn, (std::vector<int>{0, -1, 1, -1, 1, 0}));
    EXPECT_TRUE(c.groups.empty());
}

TEST(PaperCategorize, FigureTenGroupOfSixHasTwoApexes) {
    // Given Fig. 10's shape: straight legs, then an arc turning 20 degrees
    // left at points 4..9, then straight again (legs 0,0,0,0,20,...,120,120)
    const auto pts = polygon_from_legs({0, 0, 0, 0, 20, 40, 60, 80, 100, 120, 120});
    ASSERT_EQ(pts.size(), 12u);
    // When categorized
    const auto c = categorize(pts);
    // Then (the paper's text) 4 begins, 5 and 8 are middle, 6 and 7 apexes, 9 ends
    const std::vector<Category> expected{
        Category::endpoint,      Category::straight,      Category::straight, Category::straight,
        Category::smooth_begin,  Category::smooth_middle, Category::apex,     Category::apex,
        Category::smooth_middle, Category::smooth_end,    Category::straight, Category::endpoint};
    EXPECT_EQ(c.category, expected);
    ASSERT_EQ(c.groups.size(), 1u);
    EXPECT_EQ(c.groups[0].first, 4u);
    EXPECT_EQ(c.groups[0].last, 9u);
    EXPECT_EQ(c.groups[0].apex1, 6u);
    EXPECT_EQ(c.groups[0].apex2, 7u);
    EXPECT_EQ(c.groups[0].turn, 1);
    for (std::size_t i = 4; i <= 9; ++i) EXPECT_EQ(c.group_of[i], 0);
    EXPECT_EQ(c.group_of[3], -1);
}

TEST(PaperCategorize, ArcOfOddCountHasOneApex) {
    // Given 5 interior points all turning right by 30 degrees (a convex arc)
    const auto pts = polygon_from_legs({0, -30, -60, -90, -120, -150});
    // When categorized: one group 1..5, median 3
    const auto c = categorize(pts);
    ASSERT_EQ(c.groups.size(), 1u);
    EXPECT_EQ(c.groups[0].apex1, 3u);
    EXPECT_EQ(c.groups[0].apex2, 3u);
    EXPECT_EQ(c.groups[0].turn, -1);
    EXPECT_EQ(c.category[1], Category::smooth_begin);
    EXPECT_EQ(c.category[2], Category::smooth_middle);
    EXPECT_EQ(c.category[3], Category::apex);
    EXPECT_EQ(c.category[4], Category::smooth_middle);
    EXPECT_EQ(c.category[5], Category::smooth_end);
}

TEST(PaperCategorize, MixedRipplesAndGroup) {
    // Given legs 0, 40, -40, 0, 20, 40, 60, 40: turns at 1..7 are
    // +40, -80, +40, +20, +20, +20, -20 (differences of the angles)
    const auto pts = polygon_from_legs({0, 40, -40, 0, 20, 40, 60, 40});
    // When categorized
    const auto c = categorize(pts);
    // Then 1 (one neighbour is an endpoint, the other turns the other way) and
    // 2 are ripples; 3..6 form a group of four (apexes 4, 5); 7 is a ripple
    // (its only interior neighbour turns the other way)
    const std::vector<Category> expected{Category::endpoint,     Category::ripple, Category::ripple,
                                         Category::smooth_begin, Category::apex,   Category::apex,
                                         Category::smooth_end,   Category::ripple, Category::endpoint};
    EXPECT_EQ(c.category, expected);
    ASSERT_EQ(c.groups.size(), 1u);
    EXPECT_EQ(c.groups[0].first, 3u);
    EXPECT_EQ(c.groups[0].last, 6u);
}

TEST(PaperCategorize, SmallGroups) {
    // Given turns +10, +10, -20: a group of two is two apexes, then a ripple
    const auto two = categorize(polygon_from_legs({0, 10, 20, 0}));
    EXPECT_EQ(two.category[1], Category::apex);
    EXPECT_EQ(two.category[2], Category::apex);
    EXPECT_EQ(two.category[3], Category::ripple);
    ASSERT_EQ(two.groups.size(), 1u);
    EXPECT_EQ(two.groups[0].apex1, 1u);
    EXPECT_EQ(two.groups[0].apex2, 2u);
    // Given turns +10, +10, +10, -30: begin, apex, end, then a ripple
    const auto three = categorize(polygon_from_legs({0, 10, 20, 30, 0}));
    EXPECT_EQ(three.category[1], Category::smooth_begin);
    EXPECT_EQ(three.category[2], Category::apex);
    EXPECT_EQ(three.category[3], Category::smooth_end);
    EXPECT_EQ(three.category[4], Category::ripple);
}

TEST(PaperCategorize, LoneTurnBetweenStraightPointsIsASingleApex) {
    // Given turns 0, +30, 0: point 2 turns but has no turning neighbour
    const auto c = categorize(polygon_from_legs({0, 0, 30, 30}));
    EXPECT_EQ(c.category[1], Category::straight);
    EXPECT_EQ(c.category[2], Category::apex);
    EXPECT_EQ(c.category[3], Category::straight);
    ASSERT_EQ(c.groups.size(), 1u);
    EXPECT_EQ(c.groups[0].first, 2u);
    EXPECT_EQ(c.groups[0].last, 2u);
    EXPECT_EQ(c.groups[0].apex1, c.groups[0].apex2);
}

TEST(PaperCategorize, DegeneratePolygons) {
    // Coincident neighbours leave no leg to turn from: straight
    const auto c = categorize(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)});
    EXPECT_EQ(c.category, (std::vector<Category>{Category::endpoint, Category::straight, Category::straight,
                                                 Category::endpoint}));
    // Collinear within rounding (1e-17 off the line, far below tol::straight_turn)
    const auto line = categorize(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 1e-17, 0), Vec3(2, 0, 0)});
    EXPECT_EQ(line.category[1], Category::straight);
    // Two points, one point, none
    EXPECT_EQ(categorize(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0)}).category,
              (std::vector<Category>{Category::endpoint, Category::endpoint}));
    EXPECT_EQ(categorize(std::vector<Vec3>{Vec3(0, 0, 0)}).category.size(), 1u);
    EXPECT_TRUE(categorize(std::vector<Vec3>{}).category.empty());
}

TEST(PaperCategorize, ZIsIgnored) {
    // The paper's method is planar: a lifted copy categorizes the same
    const auto flat = polygon_from_legs({0, 40, -40, 0, 20, 40, 60, 40});
    auto lifted = flat;
    for (auto& p : lifted) p.z() = 5.0;
    EXPECT_EQ(categorize(lifted).category, categorize(flat).category);
}
