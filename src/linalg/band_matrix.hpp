#pragma once
// Symmetric band matrices and their LDL^T: the optimizer's energy, its
// constraint Gram matrix and ADMM's system. Internal to the library.

#include <cstddef>
#include <utility>
#include <vector>

#include "detail/large_buffer.hpp"

namespace tpsmooth::detail {

// A symmetric banded matrix, lower band stored row-wise:
// at(i, k) = A(i, i - k), k = 0..bw.
struct BandMatrix {
    std::size_t n = 0;
    std::size_t bw = 0;
    std::vector<double> a;
    BandMatrix() = default;
    BandMatrix(std::size_t n_, std::size_t bw_) : n(n_), bw(bw_) { assign_large(a, n_ * (bw_ + 1), 0.0); }
    double& at(std::size_t i, std::size_t k) { return a[i * (bw + 1) + k]; }
    double at(std::size_t i, std::size_t k) const { return a[i * (bw + 1) + k]; }
    // A(i, j) += v for |i - j| <= bw (symmetric: the lower entry).
    void add(std::size_t i, std::size_t j, double v) {
        if (i < j) std::swap(i, j);
        at(i, i - j) += v;
    }
    // y = A x for `dim` interleaved coordinates (x[i * dim + c]).
    void multiply(const std::vector<double>& x, std::vector<double>& y, std::size_t dim) const;
};

// A = L D L^T in band storage (no pivoting: A must be positive definite;
// throws SolverFailure naming the pivot otherwise). O(n bw^2).
class BandLdlt {
public:
    explicit BandLdlt(BandMatrix a);
    // Solves A x = b in place for `dim` interleaved coordinates. O(n bw dim).
    void solve(std::vector<double>& b, std::size_t dim) const;

private:
    BandMatrix l_;  // unit lower factor below the diagonal, D on it
};

}  // namespace tpsmooth::detail
