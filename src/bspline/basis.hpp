#pragma once
// The nonzero B-spline basis functions and their derivatives at one
// parameter (The NURBS Book, algorithm A2.3): interpolation, the paper's
// method and the optimizer evaluate them here. Internal to the library.

#include <array>
#include <cstddef>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::detail {

inline constexpr std::size_t max_basis = static_cast<std::size_t>(max_degree) + 1;
using BasisValues = std::array<double, max_basis>;

// A2.3's table at t in span k of the knot vector u (u[k] <= t <= u[k + 1];
// the span's right end is its polynomial's too) for degree p: the basis
// functions of each degree up to p and the knot differences, so that
// several derivative orders at one t share it.
using BasisTable = std::array<std::array<double, max_basis>, max_basis>;
BasisTable basis_table(const std::vector<double>& u, std::size_t k, std::size_t p, double t);

// The r-th derivatives (r <= p; r = 0: the values) of the p + 1 basis
// functions N_{k-p} .. N_k, from the table or from the knots.
BasisValues basis_derivatives(const BasisTable& ndu, std::size_t p, std::size_t r);
BasisValues basis_derivatives(const std::vector<double>& u, std::size_t k, std::size_t p, double t, std::size_t r);

// The first and second derivatives (the second 0 when p < 2) at one t, with
// one table: basis_derivatives(.., 1) and (.., 2), the same bits.
std::array<BasisValues, 2> basis_derivatives_12(const std::vector<double>& u, std::size_t k, std::size_t p,
                                                double t);

}  // namespace tpsmooth::detail
