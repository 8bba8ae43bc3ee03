// Large buffers: reserve_large keeps or drops the entries as asked and leaves
// room for growth; advise_huge_pages accepts any region.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "detail/large_buffer.hpp"

using tpsmooth::detail::advise_huge_pages;
using tpsmooth::detail::assign_large;
using tpsmooth::detail::reserve_large;

TEST(LargeBuffer, GrowingKeepsTheEntriesAndLeavesAQuarterOfRoom) {
    std::vector<double> v(1000);
    std::iota(v.begin(), v.end(), 0.0);
    reserve_large(v, 1'000'000, false);
    ASSERT_EQ(v.size(), 1000u);
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], static_cast<double>(i));
    EXPECT_GE(v.capacity(), 1'250'000u);
    // Filling the advised storage works as any other (8 MB: huge pages when
    // the kernel grants them).
    v.resize(1'000'000, 2.5);
    EXPECT_EQ(v.back(), 2.5);
    EXPECT_EQ(v[999], 999.0);
}

TEST(LargeBuffer, DiscardEmptiesOnlyWhenItMustGrow) {
    std::vector<double> v(10, 1.0);
    reserve_large(v, 1 << 20, true);
    EXPECT_TRUE(v.empty());
    EXPECT_GE(v.capacity(), (1u << 20) + (1u << 18));
    // With the room there, nothing changes: not the entries, not the storage.
    v.assign(100, 3.0);
    const double* before = v.data();
    reserve_large(v, 1 << 20, true);
    EXPECT_EQ(v.size(), 100u);
    EXPECT_EQ(v.data(), before);
    EXPECT_EQ(v[99], 3.0);
}

TEST(LargeBuffer, AssignSetsEveryEntry) {
    std::vector<double> v(5, 7.0);
    assign_large(v, 3'000'000, 0.0);
    ASSERT_EQ(v.size(), 3'000'000u);
    EXPECT_EQ(v.front(), 0.0);
    EXPECT_EQ(v[4], 0.0);
    EXPECT_EQ(v.back(), 0.0);
}

TEST(LargeBuffer, AdviceAcceptsSmallUnalignedAndNullRegions) {
    advise_huge_pages(nullptr, 1 << 24);
    std::vector<char> small(100);
    advise_huge_pages(small.data() + 1, small.size() - 1);
    std::vector<char> big(5 << 20);
    advise_huge_pages(big.data() + 3, big.size() - 3);
    big.back() = 'x';
    EXPECT_EQ(big.back(), 'x');
}

TEST(LargeBuffer, CopyHasTheSameEntriesAboveAndBelowTheAdviceSize) {
    using tpsmooth::detail::copy_large;
    // 600 000 doubles (4.8 MB) take the advised path, 1000 the plain copy.
    for (const std::size_t n : {std::size_t{1000}, std::size_t{600'000}}) {
        std::vector<double> v(n);
        std::iota(v.begin(), v.end(), 0.5);
        const std::vector<double> c = copy_large(v);
        ASSERT_EQ(c.size(), n);
        EXPECT_EQ(c, v);
        EXPECT_NE(c.data(), v.data());
        EXPECT_EQ(c.capacity(), n);  // exact: a copy is not grown later
    }
    EXPECT_TRUE(copy_large(std::vector<int>{}).empty());
}
