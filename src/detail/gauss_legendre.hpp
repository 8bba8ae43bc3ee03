#pragma once
// The 10-point Gauss-Legendre rule (Abramowitz & Stegun table 25.4), exact
// for polynomials of degree 19: the one rule behind arc_length and
// arc_length_curvature, so a span of a low-degree spline with a smooth
// integrand converges after one or two halvings.
#include <array>
#include <cstddef>

namespace tpsmooth::detail {

inline constexpr std::array<double, 5> gauss_legendre_nodes{0.1488743389816312, 0.4333953941292472,
                                                            0.6794095682990244, 0.8650633666889845,
                                                            0.9739065285171717};
inline constexpr std::array<double, 5> gauss_legendre_weights{0.2955242247147529, 0.2692667193099963,
                                                              0.2190863625159820, 0.1494513491505806,
                                                              0.0666713443086881};

// integral of f over [a, b]; T needs T{} == 0, T + T and T * double.
template <class T, class F>
T gauss_legendre(const F& f, double a, double b) {
    const double half = 0.5 * (b - a);
    const double mid = 0.5 * (a + b);
    T sum{};
    for (std::size_t i = 0; i < gauss_legendre_nodes.size(); ++i) {
        const double x = half * gauss_legendre_nodes[i];
        sum = sum + (f(mid - x) + f(mid + x)) * gauss_legendre_weights[i];
    }
    return sum * half;
}

}  // namespace tpsmooth::detail
