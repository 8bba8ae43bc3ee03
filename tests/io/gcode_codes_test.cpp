// The G-code reader's table of codes (src/io/gcode_codes.cpp) against
// LinuxCNC's G-code reference ("Modal Groups", "G-code quick reference").
#include <algorithm>
#include <iterator>

#include <gtest/gtest.h>

#include "io/gcode/codes.hpp"

using namespace tpsmooth::io::detail;

TEST(GcodeCodes, NamesCarryTheDecimalOnlyWhenThereIsOne) {
    EXPECT_EQ(code_name('G', 52), "G5.2");
    EXPECT_EQ(code_name('G', 0), "G0");
    EXPECT_EQ(code_name('M', 610), "M61");
    EXPECT_EQ(code_name('G', 593), "G59.3");
    EXPECT_EQ(g_name(911), "G91.1");
}

// Given every G code the reader accepts, when it is not a motion code, then
// it has a modal group: a line holding two of them cannot slip past the
// reader's check (a code added to the accepted list without its group fails
// here).
TEST(GcodeCodes, EveryAcceptedNonMotionGCodeHasAModalGroup) {
    const int motion[] = {0,   10,  20,  30,  50,  51,  52,  53,  800, 330, 331, 382, 383, 384,
                          385, 730, 740, 760, 810, 820, 830, 840, 850, 860, 870, 880, 890};
    int accepted = 0;
    for (int c = 0; c < 10000; ++c) {
        if (unsupported_g_reason(c)) continue;
        ++accepted;
        if (std::find(std::begin(motion), std::end(motion), c) != std::end(motion)) continue;
        EXPECT_TRUE(g_modal_group(c).has_value()) << g_name(c);
    }
    // expected_g_words counted by hand: motion G0 ... G5.3 8, G33 G33.1 2, G38.2-G38.5 4,
    // G73 G74 G76 3, G81-G89 9; G4 ... G53 23, G54-G59.3 9, G61 ... G91.1 8, G92 ... G92.3 4,
    // G93 ... G99 7.
    EXPECT_EQ(accepted, 8 + 2 + 4 + 3 + 9 + 23 + 9 + 8 + 4 + 7);
}

TEST(GcodeCodes, GroupNumbersAreLinuxCncs) {
    for (int c = 0; c < 10000; ++c) {
        if (const auto g = g_modal_group(c)) {
            EXPECT_LT(g->number, modal_group_count) << g_name(c);
        }
        if (const auto g = m_modal_group(c)) {
            EXPECT_LT(g->number, modal_group_count) << code_name('M', c);
        }
    }
    const std::pair<int, int> g_codes[] = {{40, 0},   {280, 0},  {301, 0},  {530, 0},  {432, 8},  {170, 2},  {190, 2},
                                           {900, 3},  {911, 4},  {940, 5},  {200, 6},  {210, 6},
                                           {400, 7},  {431, 8},  {990, 10}, {593, 12}, {611, 13},
                                           {970, 14}};
    for (const auto& [code, group] : g_codes) {
        ASSERT_TRUE(g_modal_group(code).has_value()) << g_name(code);
        EXPECT_EQ(g_modal_group(code)->number, group) << g_name(code);
    }
    const std::pair<int, int> m_codes[] = {{0, 4},  {20, 4},  {300, 4}, {60, 6},  {610, 6},  {30, 7},
                                           {50, 7}, {70, 8},  {90, 8},  {480, 9}, {1000, 10}, {1990, 10}};
    for (const auto& [code, group] : m_codes) {
        ASSERT_TRUE(m_modal_group(code).has_value()) << code_name('M', code);
        EXPECT_EQ(m_modal_group(code)->number, group) << code_name('M', code);
    }
    // Motion codes and codes outside every group.
    EXPECT_FALSE(g_modal_group(10).has_value());
    EXPECT_FALSE(g_modal_group(800).has_value());
    EXPECT_FALSE(m_modal_group(2000).has_value());
}
