#pragma once
// Internals of smooth_optimal, exposed for tests: the banded energy, the
// Bezier constraint rows of D, the solvers and the curvature model. Not a
// public API.

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "bspline/basis.hpp"
#include "detail/large_buffer.hpp"
#include "linalg/band_matrix.hpp"

namespace tpsmooth::smooth::detail {

// The band matrix and its LDL^T (linalg/band_matrix.hpp).
using tpsmooth::detail::BandLdlt;
using tpsmooth::detail::BandMatrix;

// The basis functions' derivatives (bspline/basis.hpp).
using tpsmooth::detail::basis_derivatives;
using tpsmooth::detail::basis_derivatives_12;

// Span table of a spline: the index k of each non-empty span (knots[k] <
// knots[k+1]); its local control points are k - p .. k.
std::vector<std::size_t> nonempty_spans(const BSpline& s);

// Bezier extraction of span k: row i holds the weights of the local control
// points k-p..k in the i-th Bezier point (blossom f(a^{p-i} b^i)).
// (p+1) x (p+1), row-major.
std::vector<double> bezier_extraction(const BSpline& s, std::size_t k);
void bezier_extraction(const BSpline& s, std::size_t k, double* out);

// Control points of the piece [j/M, (j+1)/M] of a degree-p Bezier as weights
// of its p+1 points: table[(j * (p+1) + i) * (p+1) + l]. M >= 1.
std::vector<double> subdivision_table(int p, int pieces);

// Local Gram matrices of integral over span k of N_a^(r)(t) N_b^(r)(t) dt,
// r = min(2, p), exact (Gauss-Legendre with p - r + 1 nodes): (p+1)^2.
std::vector<double> span_energy(const BSpline& s, std::size_t k);
void span_energy(const BSpline& s, std::size_t k, double* out);

// The energy integral |Q^(r)|^2 dt of a spline, by the same quadrature
// (r = min(2, p)): the objective the optimizer reports.
double bending_energy(const BSpline& s);
// ... with span q of nonempty_spans(s) weighted by span_weights[q] (empty: 1).
double bending_energy(const BSpline& s, const std::vector<double>& span_weights);

}  // namespace tpsmooth::smooth::detail

namespace tpsmooth::smooth::detail {

// The linear map Delta -> control points of D's Bezier segments, span s cut
// into pieces[s] uniform pieces (shared ends counted once inside a span; the
// last point of a span is the first of the next). Row r is a point of D.
class ConstraintRows {
public:
    ConstraintRows(const BSpline& basis, std::vector<int> pieces);
    // The same spans with other piece counts (no new Bezier extraction).
    ConstraintRows(const ConstraintRows& base, std::vector<int> pieces);
    std::size_t rows() const { return offset_.back(); }
    std::size_t spans() const { return spans_.size(); }
    std::size_t span_begin(std::size_t s) const { return offset_[s]; }
    std::size_t span_end(std::size_t s) const { return offset_[s + 1]; }
    int pieces(std::size_t s) const { return pieces_[s]; }
    const std::vector<int>& all_pieces() const { return pieces_; }
    std::size_t knot_index(std::size_t s) const { return spans_[s]; }
    // Bezier points of span s of the spline with control points x (dim-interleaved).
    void bezier_points(std::size_t s, const std::vector<double>& x, std::size_t dim, double* out) const;
    // The rows of span s of A x (span_end(s) - span_begin(s) points, at
    // most 64 p + 1) into out.
    void span_rows(std::size_t s, const std::vector<double>& x, std::size_t dim, double* out) const;
    // y = A x (rows * dim), out = A^T y (vars * dim).
    void apply(const std::vector<double>& x, std::vector<double>& y, std::size_t dim) const;
    void apply_transpose(const std::vector<double>& y, std::vector<double>& out, std::size_t dim) const;
    // m += rho * A^T A (band p).
    void add_gram(BandMatrix& m, double rho) const;

    // Weights of the local control points knot_index(s)-p .. knot_index(s)
    // in row span_begin(s) + l.
    void row_weights(std::size_t s, std::size_t l, double* w) const;
    std::size_t degree() const { return p_; }
    std::size_t vars() const { return vars_; }
    // Span s's Bezier extraction ((p+1)^2, row-major) and its subdivision
    // table (subdivision_table(p, pieces(s))).
    const double* extraction(std::size_t s) const { return &(*extraction_)[s * (p_ + 1) * (p_ + 1)]; }
    const double* piece_table(std::size_t s) const { return table(pieces_[s]).data(); }
    // The same table row by row of the span, each weight twice (a pair of
    // SIMD lanes, so the barrier kernel multiplies without a shuffle): entry
    // 2 (l (p+1) + a) and the next are the weight of Bezier point a in row
    // span_begin(s) + l. No division by p per row to find the piece.
    const double* row_table(std::size_t s) const { return row_table_of(pieces_[s]).data(); }

private:
    const std::vector<double>& row_table_of(int m) const;
    const std::vector<double>& table(int m) const;
    void set_pieces();  // offsets and tables of pieces_, checked
    static std::vector<double> rows_of_table(std::size_t p, int m, const std::vector<double>& t);

    std::size_t p_;
    std::size_t vars_;
    std::vector<std::size_t> spans_;
    std::vector<int> pieces_;
    std::vector<std::size_t> offset_;
    std::shared_ptr<const std::vector<double>> extraction_;  // per span, (p+1)^2; shared by refinements
    std::vector<std::vector<double>> tables_;  // index log2(M)
    std::vector<std::vector<double>> row_tables_;  // index log2(M), (M p + 1) (p + 1) 2
};

}  // namespace tpsmooth::smooth::detail

namespace tpsmooth::smooth::detail {

struct AdmmSettings {
    double radius = 0.0;       // R: every row of A x in the ball |.| <= R
    int max_iterations = 1000;
    double eps_primal = 1e-3;  // max_r |A_r x - z_r| <= eps_primal * R
    double eps_dual = 1e-3;    // |rho A^T (z - z_prev)|_inf <= eps_dual * scale of the gradient
    double eps_energy = 1e-3;  // or: relative change of the energy between two checks <= this
    double energy_offset = 0.0;  // P^T H P, so that the energy reported is that of Q
    int check_every = 10;      // residuals and rho balancing every this many iterations
    int max_centrings = 0;     // barrier: return after this many centrings (0: until converged), t grown
    bool h_interleaved = false;  // barrier: h is (n dim)^2 on interleaved coordinates, bandwidth < dim (p+1)
    bool primal_dual = false;    // barrier: the primal-dual barrier (multipliers of their own) instead of the primal one
};

struct AdmmState {  // warm start: carried from one call to the next
    std::vector<double> x, z, u;  // vars*dim, rows*dim, rows*dim (u scaled by 1/rho)
    double rho = 0.0;              // 0: chosen from the traces of H and A^T A
};

struct AdmmOutcome {
    int iterations = 0;
    double primal = 0.0;  // max row residual (mm)
    double dual = 0.0;    // relative dual residual
    double energy = 0.0;  // (P + x)^T H (P + x) at the last check
    bool converged = false;
};

// Stops when the primal residual is small and either the dual residual or
// the relative change of the energy between checks is.
// min 1/2 x^T H x + g^T x  s.t. |A_r x| <= R for every row, x_i = 0 where
// fixed[i]; one coordinate block per dimension sharing H and A. ADMM with
// over-relaxation 1.6 and residual balancing (a refactorization, O(n), only
// when rho changes). Deterministic: a fixed order of floating operations.
AdmmOutcome admm_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                       const ConstraintRows& a, std::size_t dim, const AdmmSettings& settings, AdmmState& state);

// The same problem by an interior point method: minimize
// t f(x) - sum_r log(R^2 - |A_r x|^2) for t growing by 20, each by Newton
// steps on the block-banded Hessian (bandwidth dim (p+1) - 1, coordinates
// interleaved). settings.primal_dual (the optimizer's default): the rows'
// multipliers are variables of their own (primal-dual barrier, workspace
// lambda) and the stop is a certified duality gap <= eps_energy * E (the
// larger of two weak-duality bounds, see optimal_barrier.cpp);
// otherwise the primal barrier (Armijo line search) stopping when the gap
// bound 2 m / t falls below eps_energy * max(E, 1e-8 E(0)). Every iterate
// is strictly feasible, so the rows hold at the end without back-off; some
// 20-60 Newton steps nearly independent of n, each O(n). x must enter
// strictly feasible (x = 0 is). At most max_iterations Newton steps.
AdmmOutcome barrier_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                          const ConstraintRows& a, std::size_t dim, const AdmmSettings& settings,
                          std::vector<double>& x, double& t);

// The buffers of barrier_solve (one rows * dim vector, vars * dim vectors,
// the band matrix), kept by a caller that solves many times on paths of the
// same size: no allocation (nor first-touch page faults) per call.
struct BarrierWorkspace {
    std::vector<double> y, ad, hx, grad, dx, hd;  // y = A x; ad: A dx of the step (primal barrier only)
    BandMatrix k;
    // Primal-dual only: the multipliers of the rows (cleared for a new
    // problem), the pieces and row offsets they belong to, and scratch.
    std::vector<double> lambda, lambda_spare;
    std::vector<int> lambda_pieces;
    std::vector<std::size_t> lambda_offsets;
    std::vector<double> rhs, tmp;
};
AdmmOutcome barrier_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                          const ConstraintRows& a, std::size_t dim, const AdmmSettings& settings,
                          std::vector<double>& x, double& t, BarrierWorkspace& work);

}  // namespace tpsmooth::smooth::detail

namespace tpsmooth::smooth::detail {

// The curvature stage of smooth_optimal: Q' and Q'' at sample parameters as
// weights of the local control points, so that the model below is banded.
struct CurvatureSamples {
    std::size_t p = 0;
    std::vector<std::size_t> first;  // index of the first local control point of each sample
    std::vector<double> d1, d2;      // p+1 weights per sample
    std::vector<char> metric;        // 1: a sample of curvature_stats (u = a + j (b-a) / precision, and the end)
};

// per_span = 2 precision samples per non-empty span at u = a + j (b-a) / per_span,
// plus the last end point; every second one (and the end) is a metric sample.
CurvatureSamples curvature_samples(const BSpline& basis, int precision);

// kappa at every sample of the spline with control points q (dim-interleaved).
std::vector<double> sample_curvature(const CurvatureSamples& cs, const std::vector<double>& q, std::size_t dim);

// The mean of kappa over the metric samples.
double metric_mean(const CurvatureSamples& cs, const std::vector<double>& kappa);

// The iteratively reweighted Gauss-Newton model of sum_j kappa_j (an L1 norm
// of the curvature) around control points q: with the curvature vector
// r_j = (I - T_j T_j^T) Q''_j / |Q'_j|^2 (|r_j| = kappa_j) linearized,
// r_j(q + d) ~ r_j + G_j d, and c_j = 1 / max(kappa_j, floor),
//   model(q + d) = value + 2 b^T d + d^T h d = sum_j c_j |r_j + G_j d|^2,
// whose value at q is sum_j kappa_j^2 / max(kappa_j, floor). h is an
// (n dim)^2 band matrix on interleaved coordinates, bandwidth dim (p+1) - 1.
struct CurvatureModel {
    BandMatrix h;
    std::vector<double> b;
    double value = 0.0;
};
CurvatureModel curvature_model(const CurvatureSamples& cs, const std::vector<double>& q, std::size_t n,
                               std::size_t dim, double floor);

// One curvature round's QP in the control point moves x, around x_k (q = P + x_k,
// whose metric_mean is `mean`):
//   x^T h x / 2 + g^T x (+ offset / 2) = the model at q with floor
//   floor_share * mean kappa, plus mu |x - x_k|^2 (mu = proximal * mean
//   diagonal of the model: a trust region, the linearization holds near q
//   only), plus eps (P + x)^T H_E (P + x) with eps E(q) = energy_share *
//   model value (h_energy: the n x n bending energy, band p).
struct CurvatureRound {
    BandMatrix h;
    std::vector<double> g;
    double offset = 0.0;
    double model_value = 0.0;  // 0: straight already
};
CurvatureRound curvature_round(const CurvatureSamples& cs, const std::vector<double>& pv,
                               const std::vector<double>& xk, double mean, const BandMatrix& h_energy,
                               std::size_t dim, double floor_share, double proximal, double energy_share);

}  // namespace tpsmooth::smooth::detail
