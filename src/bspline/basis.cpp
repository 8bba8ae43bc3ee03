#include "bspline/basis.hpp"

#include <utility>

namespace tpsmooth::detail {

BasisTable basis_table(const std::vector<double>& u, std::size_t k, std::size_t p, double t) {
    BasisTable ndu{};
    std::array<double, max_basis> left{}, right{};
    ndu[0][0] = 1.0;
    for (std::size_t j = 1; j <= p; ++j) {
        left[j] = t - u[k + 1 - j];
        right[j] = u[k + j] - t;
        double saved = 0.0;
        for (std::size_t s = 0; s < j; ++s) {
            ndu[j][s] = right[s + 1] + left[j - s];
            const double temp = ndu[s][j - 1] / ndu[j][s];
            ndu[s][j] = saved + right[s + 1] * temp;
            saved = left[j - s] * temp;
        }
        ndu[j][j] = saved;
    }
    return ndu;
}

BasisValues basis_derivatives(const BasisTable& ndu, std::size_t p, std::size_t r) {
    BasisValues out{};
    if (r == 0) {
        for (std::size_t j = 0; j <= p; ++j) out[j] = ndu[j][p];
        return out;
    }
    std::array<std::array<double, max_basis>, 2> a{};
    for (std::size_t s = 0; s <= p; ++s) {
        const long ls = static_cast<long>(s);
        const long lp = static_cast<long>(p);
        std::size_t s1 = 0, s2 = 1;
        a = {};
        a[0][0] = 1.0;
        double d = 0.0;
        for (std::size_t kk = 1; kk <= r; ++kk) {
            d = 0.0;
            const long rk = ls - static_cast<long>(kk);
            const long pk = lp - static_cast<long>(kk);
            if (ls >= static_cast<long>(kk)) {
                a[s2][0] = a[s1][0] / ndu[static_cast<std::size_t>(pk + 1)][static_cast<std::size_t>(rk)];
                d = a[s2][0] * ndu[static_cast<std::size_t>(rk)][static_cast<std::size_t>(pk)];
            }
            const long j1 = rk >= -1 ? 1 : -rk;
            const long j2 = (ls - 1 <= pk) ? static_cast<long>(kk) - 1 : lp - ls;
            for (long j = j1; j <= j2; ++j) {
                const auto uj = static_cast<std::size_t>(j);
                a[s2][uj] = (a[s1][uj] - a[s1][uj - 1]) /
                            ndu[static_cast<std::size_t>(pk + 1)][static_cast<std::size_t>(rk + j)];
                d += a[s2][uj] * ndu[static_cast<std::size_t>(rk + j)][static_cast<std::size_t>(pk)];
            }
            if (ls <= pk) {
                a[s2][kk] = -a[s1][kk - 1] / ndu[static_cast<std::size_t>(pk + 1)][s];
                d += a[s2][kk] * ndu[s][static_cast<std::size_t>(pk)];
            }
            std::swap(s1, s2);
        }
        out[s] = d;
    }
    double f = static_cast<double>(p);
    for (std::size_t kk = 1; kk < r; ++kk) f *= static_cast<double>(p - kk);
    for (std::size_t j = 0; j <= p; ++j) out[j] *= f;
    return out;
}

BasisValues basis_derivatives(const std::vector<double>& u, std::size_t k, std::size_t p, double t, std::size_t r) {
    return basis_derivatives(basis_table(u, k, p, t), p, r);
}

std::array<BasisValues, 2> basis_derivatives_12(const std::vector<double>& u, std::size_t k, std::size_t p,
                                                double t) {
    const BasisTable ndu = basis_table(u, k, p, t);
    return {basis_derivatives(ndu, p, 1), p >= 2 ? basis_derivatives(ndu, p, 2) : BasisValues{}};
}

}  // namespace tpsmooth::detail
