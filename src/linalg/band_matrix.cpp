#include "linalg/band_matrix.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::detail {
namespace {

// BandMatrix::multiply with the number of coordinates fixed (D > 0) or not
// (D = 0, dim at run time); the same operations in the same order.
template <std::size_t D>
void band_multiply(const BandMatrix& m, const std::vector<double>& x, std::vector<double>& y, std::size_t dim_rt) {
    const std::size_t dim = D > 0 ? D : dim_rt, bw = m.bw;
    y.assign(m.n * dim, 0.0);
    for (std::size_t i = 0; i < m.n; ++i) {
        const double* row = &m.a[i * (bw + 1)];
        for (std::size_t c = 0; c < dim; ++c) y[i * dim + c] += row[0] * x[i * dim + c];
        for (std::size_t k = 1; k <= bw && k <= i; ++k) {
            const double v = row[k];
            const std::size_t j = i - k;
            for (std::size_t c = 0; c < dim; ++c) {
                y[i * dim + c] += v * x[j * dim + c];
                y[j * dim + c] += v * x[i * dim + c];
            }
        }
    }
}

void ldlt_factor(BandMatrix& l) {
    const std::size_t bw = l.bw;
    for (std::size_t j = 0; j < l.n; ++j) {
        // Row j of L against the rows above it (only within the band).
        for (std::size_t k = std::min(bw, j); k >= 1; --k) {
            const std::size_t c = j - k;  // column
            double v = l.at(j, k);
            // Shared column col = j - m: L(j,col) L(c,col) D(col).
            for (std::size_t m = k + 1; m <= bw && m <= j; ++m) v -= l.at(j, m) * l.at(c, m - k) * l.at(j - m, 0);
            l.at(j, k) = v / l.at(c, 0);
        }
        double d = l.at(j, 0);
        for (std::size_t k = 1; k <= bw && k <= j; ++k) d -= l.at(j, k) * l.at(j, k) * l.at(j - k, 0);
        if (!(d > 0.0))
            throw SolverFailure(fmt::format("pivot {} of the optimizer's system is {}, expected > 0", j, d));
        l.at(j, 0) = d;
    }
}

void ldlt_solve(const BandMatrix& l, std::vector<double>& b, std::size_t dim) {
    const std::size_t n = l.n, bw = l.bw;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 1; k <= bw && k <= i; ++k)
            for (std::size_t c = 0; c < dim; ++c) b[i * dim + c] -= l.at(i, k) * b[(i - k) * dim + c];
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < dim; ++c) b[i * dim + c] /= l.at(i, 0);
    for (std::size_t i = n; i-- > 0;)
        for (std::size_t k = 1; k <= bw && i + k < n; ++k)
            for (std::size_t c = 0; c < dim; ++c) b[i * dim + c] -= l.at(i + k, k) * b[(i + k) * dim + c];
}

}  // namespace

void BandMatrix::multiply(const std::vector<double>& x, std::vector<double>& y, std::size_t dim) const {
    switch (dim) {
        case 1: return band_multiply<1>(*this, x, y, 1);
        case 2: return band_multiply<2>(*this, x, y, 2);
        case 3: return band_multiply<3>(*this, x, y, 3);
        default: return band_multiply<0>(*this, x, y, dim);
    }
}

BandLdlt::BandLdlt(BandMatrix a) : l_(std::move(a)) { ldlt_factor(l_); }

void BandLdlt::solve(std::vector<double>& b, std::size_t dim) const { ldlt_solve(l_, b, dim); }

}  // namespace tpsmooth::detail
