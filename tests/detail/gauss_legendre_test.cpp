// The shared 10-point Gauss-Legendre rule against closed-form integrals.
#include <gtest/gtest.h>

#include <cmath>

#include "detail/gauss_legendre.hpp"

namespace {

using tpsmooth::detail::gauss_legendre;

TEST(GaussLegendre, WeightsSumToTheIntervalLength) {
    EXPECT_NEAR(gauss_legendre<double>([](double) { return 1.0; }, -1.0, 1.0), 2.0, 1e-15);
    EXPECT_NEAR(gauss_legendre<double>([](double) { return 1.0; }, 2.0, 5.0), 3.0, 1e-14);
}

TEST(GaussLegendre, ExactUpToDegreeNineteenNotTwenty) {
    // integral of u^k over [0, 2] = 2^(k+1) / (k+1).
    auto power = [](int k) { return [k](double u) { return std::pow(u, k); }; };
    for (int k = 0; k <= 19; ++k) {
        const double exact = std::pow(2.0, k + 1) / (k + 1);
        EXPECT_NEAR(gauss_legendre<double>(power(k), 0.0, 2.0), exact, 1e-13 * exact) << "degree " << k;
    }
    const double exact20 = std::pow(2.0, 21) / 21;
    // The rule's error term for u^20 on [0, 2]: ~3e-11 relative, far above rounding.
    EXPECT_GT(std::abs(gauss_legendre<double>(power(20), 0.0, 2.0) - exact20), 1e-12 * exact20);
}

TEST(GaussLegendre, SmoothIntegrandAndVectorValues) {
    // integral of cos over [0, pi/2] = 1; of exp over [0, 1] = e - 1.
    EXPECT_NEAR(gauss_legendre<double>([](double u) { return std::cos(u); }, 0.0, M_PI / 2), 1.0, 1e-14);
    struct Pair {
        double a = 0.0, b = 0.0;
        Pair operator+(const Pair& o) const { return {a + o.a, b + o.b}; }
        Pair operator*(double w) const { return {a * w, b * w}; }
    };
    const Pair p = gauss_legendre<Pair>([](double u) { return Pair{std::exp(u), u * u}; }, 0.0, 1.0);
    EXPECT_NEAR(p.a, std::exp(1.0) - 1.0, 1e-14);
    EXPECT_NEAR(p.b, 1.0 / 3.0, 1e-15);
}

}  // namespace
