// The optimizer's QP by a primal log-barrier method (Boyd & Vandenberghe,
// Convex Optimization, sec. 11.3): Newton steps on a block-banded Hessian,
// so the work per step is O(n) and the number of steps barely depends on n
// (ADMM needed about 1500 iterations on the noisy benchmark path).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "smooth/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {

using tpsmooth::detail::assign_large;
using tpsmooth::detail::reserve_large;

// t <- 20 t per centring (B&V 11.3.3: 10..20 typical): with the inexact
// centring below, fewer Newton steps than 10 on the noisy benchmark paths;
// 50 makes a centring stall.
constexpr double barrier_growth = 20.0;

// The primal-dual method evaluates its certified duality gap once the bound
// 2 m mu is below this multiple of the stopping rule (see dual_bound).
constexpr double certify_from = 10.0;
// Centred when lambda^2 / 2 <= 1e-3 m: the suboptimality of an inexact centre
// is about lambda^2 / t, a tenth of a percent of the gap bound m / t, so a
// tighter centre buys nothing (B&V 11.3.3); an absolute 1e-4 cost 2x steps.
double centring_tol(std::size_t m) { return std::max(1e-4, 1e-3 * static_cast<double>(m)); }
constexpr double armijo = 0.25;
constexpr int max_backtracks = 60;


// The per-row work of a Newton step with the degree P and the dimension D
// fixed at compile time (unrolled loops, no integer division by a runtime p),
// in the same order of floating operations as ConstraintRows' own loops.
// One row's share of the gradient and the Hessian (Kernel::grad_hess).
struct RowWeights {
    double g, iso, rank;
};

// The primal log-barrier's: -log(R^2 - |y|^2) has gradient 2 y / s and
// Hessian 2 I / s + 4 y y^T / s^2 in y.
struct BarrierWeights {
    double r2;
    RowWeights operator()(std::size_t, double nn) const {
        const double inv = 1.0 / (r2 - nn);
        return {2.0 * inv, 2.0 * inv, 4.0 * inv * inv};
    }
};

template <std::size_t P, std::size_t D>
struct Kernel {
    // Two doubles in one SSE2 register (a GCC/Clang vector extension): each
    // lane is rounded as the scalar operation would be, so the packed loops
    // below keep every bit of the scalar ones at about half the instructions.
    using v2 = double __attribute__((vector_size(16)));
    static v2 load2(const double* p) {
        v2 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }

    static constexpr std::size_t P1 = P + 1, LD = P1 * D, BW = LD - 1;
    static constexpr std::size_t max_span_rows = 64 * P + 1;
    static constexpr std::size_t PV = (P1 + 1) / 2;  // vectors of P1 weights (the last lane 0 when P1 is odd)

    // The span's extraction as vectors along its columns, zero-padded.
    static void extraction_vectors(const double* e, v2 (&ev)[P1][PV]) {
        for (std::size_t q = 0; q < P1; ++q)
            for (std::size_t k = 0; k < PV; ++k)
                ev[q][k] = v2{e[q * P1 + 2 * k], 2 * k + 1 < P1 ? e[q * P1 + 2 * k + 1] : 0.0};
    }

    // The rows of span s of A x into out (ConstraintRows::apply's loops);
    // the primal-dual step makes A dx with it span by span, never storing it.
    static void span_rows(const ConstraintRows& a, std::size_t s, const double* x, double* out) {
        const double* t = a.row_table(s);
        const std::size_t rn = a.span_end(s) - a.span_begin(s);
        if constexpr (D == 2) {
            v2 bv[P1];
            bezier_vectors(a, s, x, bv);
            for (std::size_t l = 0; l < rn; ++l) {
                const v2 v = row_of(&t[l * P1 * 2], bv);
                std::memcpy(&out[l * D], &v, sizeof v);
            }
        } else {
            const std::size_t k0 = a.knot_index(s) - P;
            const double* e = a.extraction(s);
            double b[P1 * D];
            for (std::size_t i = 0; i < P1; ++i)
                for (std::size_t c = 0; c < D; ++c) {
                    double v = 0.0;
                    for (std::size_t j = 0; j < P1; ++j) v += e[i * P1 + j] * x[(k0 + j) * D + c];
                    b[i * D + c] = v;
                }
            for (std::size_t l = 0; l < rn; ++l) {
                const double* w = &t[l * P1 * 2];
                for (std::size_t c = 0; c < D; ++c) {
                    double v = w[0] * b[c];
                    for (std::size_t q = 1; q < P1; ++q) v += w[2 * q] * b[q * D + c];
                    out[l * D + c] = v;
                }
            }
        }
    }

    // D = 2: span s's Bezier points of the spline with control points x,
    // one vector each, and a row of them (w: its row_table entry).
    static void bezier_vectors(const ConstraintRows& a, std::size_t s, const double* x, v2 (&bv)[P1]) {
        const std::size_t k0 = a.knot_index(s) - P;
        const double* e = a.extraction(s);
        for (std::size_t i = 0; i < P1; ++i) {
            v2 v = e[i * P1] * load2(&x[k0 * D]);
            for (std::size_t j = 1; j < P1; ++j) v += e[i * P1 + j] * load2(&x[(k0 + j) * D]);
            bv[i] = v;
        }
    }
    static v2 row_of(const double* w, const v2 (&bv)[P1]) {
        v2 v = load2(&w[0]) * bv[0];
        for (std::size_t q = 1; q < P1; ++q) v += load2(&w[2 * q]) * bv[q];
        return v;
    }

    static void apply(const ConstraintRows& a, const std::vector<double>& x, std::vector<double>& y) {
        // Every entry is overwritten: when the rows outgrow y (a refinement),
        // free it first and leave room for the next refinements, instead of
        // a doubling copy that holds both (the peak memory at 10^6 points).
        const std::size_t size = a.rows() * D;
        reserve_large(y, size, true);
        y.resize(size);
        for (std::size_t s = 0; s < a.spans(); ++s) span_rows(a, s, x.data(), &y[a.span_begin(s) * D]);
    }

    // -sum_r log(R^2 - |y_r + alpha ad_r|^2) (ad: none when null), or false
    // when a row leaves the open ball. One log per run of rows instead of
    // one per row: the slacks are multiplied while the product stays well
    // inside the double range (a log per row is a seventh of a Newton step).
    static bool barrier(const std::vector<double>& y, const double* ad, double alpha, double r2, double& phi) {
        phi = 0.0;
        double prod = 1.0;
        const std::size_t m = y.size() / D;
        for (std::size_t r = 0; r < m; ++r) {
            double nn = 0.0;
            if constexpr (D == 2) {
                const v2 v = load2(&y[r * D]) + (ad ? alpha * load2(&ad[r * D]) : v2{0.0, 0.0});
                const v2 vv = v * v;
                nn = vv[0] + vv[1];
            } else {
                for (std::size_t c = 0; c < D; ++c) {
                    const double v = y[r * D + c] + (ad ? alpha * ad[r * D + c] : 0.0);
                    nn += v * v;
                }
            }
            const double s = r2 - nn;
            if (!(s > 0.0)) return false;
            prod *= s;
            if (prod < 1e-150 || prod > 1e150) phi -= std::log(prod), prod = 1.0;
        }
        phi -= std::log(prod);
        return true;
    }

    // A row's |y|^2, y . ad and |ad|^2 (y: its point, ad: A_r d).
    struct RowDots {
        double yy = 0.0, yd = 0.0, dd = 0.0;
    };
    static RowDots dots(const double* y, const double* ad) {
        RowDots q;
        for (std::size_t c = 0; c < D; ++c) {
            q.yy += y[c] * y[c];
            q.yd += y[c] * ad[c];
            q.dd += ad[c] * ad[c];
        }
        return q;
    }

    // alpha lowered to 0.99 of the step at which the row leaves the ball
    // (|y + alpha ad|^2 = R^2, a quadratic in alpha), when that comes before
    // reach = alpha / 0.99; the root is needed only then.
    static void limit_step(const RowDots& q, double r2_ball, double& alpha, double& reach) {
        if (q.dd <= 0.0) return;
        // A ball smaller by 1e-12 of R^2: rounding in y's update (of order
        // 1e-16 R^2) then cannot put a row on or past the sphere.
        const double r2 = r2_ball * (1.0 - 1e-12);
        if (q.yy + reach * (2.0 * q.yd + reach * q.dd) < r2) return;
        // The root without cancellation: moving outwards (yd > 0) near the
        // sphere, -yd + sqrt(yd^2 + dd s) loses every digit of a root of
        // order s / yd and can step past the sphere (a 3-D surfacing pass
        // left the ball there and its next system had negative pivots).
        const double s = std::max(r2 - q.yy, 0.0);
        const double disc = std::sqrt(q.yd * q.yd + q.dd * s);
        const double root = q.yd > 0.0 ? s / (q.yd + disc) : (disc - q.yd) / q.dd;
        alpha = std::min(alpha, 0.99 * root);
        reach = alpha / 0.99;
    }

    // ad = A d, and the largest alpha <= 1 (times 0.99) keeping every row of
    // y + alpha ad inside the ball. ad is kept for the primal barrier's line
    // search and update: one sweep of the subdivision per Newton step instead
    // of three (memory for speed).
    static double max_step(const ConstraintRows& a, const std::vector<double>& y, const double* d, double r2,
                           std::vector<double>& ad) {
        if (ad.capacity() < y.size()) {
            std::vector<double>().swap(ad);
            ad.reserve(y.capacity());
        }
        ad.resize(y.size());
        double alpha = 1.0, reach = alpha / 0.99;
        for (std::size_t sp = 0; sp < a.spans(); ++sp) {
            const std::size_t r0 = a.span_begin(sp), rn = a.span_end(sp) - r0;
            span_rows(a, sp, d, &ad[r0 * D]);
            for (std::size_t l = 0; l < rn; ++l)
                limit_step(dots(&y[(r0 + l) * D], &ad[(r0 + l) * D]), r2, alpha, reach);
        }
        return alpha;
    }

    // The primal-dual step's multiplier change of a row, from the linearized
    // lambda s = mu.
    static double dlambda(const RowDots& q, double lambda, double mu, double r2) {
        const double s = r2 - q.yy;
        return (mu - lambda * s + 2.0 * lambda * q.yd) / s;
    }

    // The primal-dual step lengths: the primal one as max_step's, the dual
    // one the largest <= 1 (times 0.99) keeping every lambda > 0. A d is
    // made span by span and not kept (step_update makes it again): one sweep
    // of the rows reading y and lambda instead of four passes over y, A d
    // and lambda (memory-bound at 10^6 points: 6 M rows, ~100 MB each).
    static std::pair<double, double> step_lengths(const ConstraintRows& a, const std::vector<double>& y,
                                                  const double* d, const std::vector<double>& lambda, double mu,
                                                  double r2) {
        double alpha = 1.0, reach = alpha / 0.99, alpha_d = 1.0;
        double as[max_span_rows * D];
        for (std::size_t sp = 0; sp < a.spans(); ++sp) {
            const std::size_t r0 = a.span_begin(sp), rn = a.span_end(sp) - r0;
            span_rows(a, sp, d, as);
            for (std::size_t l = 0; l < rn; ++l) {
                const RowDots q = dots(&y[(r0 + l) * D], &as[l * D]);
                const double dl = dlambda(q, lambda[r0 + l], mu, r2);
                if (dl < 0.0) alpha_d = std::min(alpha_d, -0.99 * lambda[r0 + l] / dl);
                limit_step(q, r2, alpha, reach);
            }
        }
        return {alpha, alpha_d};
    }

    // lambda += alpha_d dlambda and y += alpha_p A d, row by row (dlambda
    // from the rows before the step, as step_lengths took it).
    static void step_update(const ConstraintRows& a, std::vector<double>& y, const double* d,
                            std::vector<double>& lambda, double mu, double r2, double alpha_p, double alpha_d) {
        double as[max_span_rows * D];
        for (std::size_t sp = 0; sp < a.spans(); ++sp) {
            const std::size_t r0 = a.span_begin(sp), rn = a.span_end(sp) - r0;
            span_rows(a, sp, d, as);
            for (std::size_t l = 0; l < rn; ++l) {
                double* yr = &y[(r0 + l) * D];
                const double* ar = &as[l * D];
                lambda[r0 + l] += alpha_d * dlambda(dots(yr, ar), lambda[r0 + l], mu, r2);
                for (std::size_t c = 0; c < D; ++c) yr[c] += alpha_p * ar[c];
            }
        }
    }

    // grad = A^T (g_r y_r) and k += sum_r (w_r w_r^T) (x) M_r, M_r =
    // iso_r I + rank_r y_r y_r^T (for the primal barrier the Hessian of
    // -log(R^2 - |y|^2)). M_r is symmetric D x D, so per span the sums
    // S_cd = sum_r M_r(c, d) w_r w_r^T (c <= d, each a symmetric P1 x P1)
    // carry the whole (p+1) D block: D(D+1)/2 multiply-adds per entry of
    // w w^T instead of the (p+1) D square of the Kronecker product.
    static constexpr std::size_t NM = D * (D + 1) / 2;
    static constexpr std::size_t pair(std::size_t c, std::size_t d) {  // c <= d
        return c * D - c * (c + 1) / 2 + d;
    }
    // The NW products w_a w_b (b <= a) of w w^T, two per vector: lanes
    // 2 v and 2 v + 1 of vector v are w[lhs] w[rhs]. Along the diagonals
    // (w_i w_{i+k}, i, i+1 in one vector) a vector is one packed product of
    // w's own vectors (k even) or of w and w shifted by one lane (k odd);
    // the last products of the odd-length diagonals share vectors.
    static constexpr std::size_t NW = P1 * (P1 + 1) / 2, NV = (NW + 1) / 2;
    struct ProductLanes {
        std::array<std::size_t, 2 * NV> lhs{}, rhs{};
    };
    static constexpr ProductLanes products = [] {
        ProductLanes pl{};
        std::size_t n = 0;
        for (std::size_t k = 0; k < P1; ++k)
            for (std::size_t i = 0; i + 1 < P1 - k; i += 2) {
                pl.lhs[n] = i, pl.rhs[n++] = i + k;
                pl.lhs[n] = i + 1, pl.rhs[n++] = i + 1 + k;
            }
        for (std::size_t k = 0; k < P1; ++k)
            if ((P1 - k) % 2 == 1) pl.lhs[n] = P - k, pl.rhs[n++] = P;
        // An odd NW leaves one lane: w_0 w_0 again, never read.
        return pl;
    }();
    static constexpr std::size_t lane(std::size_t aa, std::size_t bb) {  // of w_aa w_bb, bb <= aa
        for (std::size_t n = 0; n < NW; ++n)
            if (products.lhs[n] == bb && products.rhs[n] == aa) return n;
        return 2 * NV;  // not reached: every product has its lane
    }
    // The block's lower triangle, row by row: entry (aa D + c, bb D + d),
    // j <= i, is lane(aa, bb) of S_cd (NV vectors, as doubles).
    static constexpr std::size_t NB = LD * (LD + 1) / 2;
    static constexpr std::array<std::size_t, NB> block_source = [] {
        std::array<std::size_t, NB> v{};
        std::size_t n = 0;
        for (std::size_t i = 0; i < LD; ++i)
            for (std::size_t j = 0; j <= i; ++j) {
                const std::size_t aa = i / D, c = i % D, bb = j / D, d = j % D;
                v[n++] = pair(std::min(c, d), std::max(c, d)) * 2 * NV + lane(aa, bb);
            }
        return v;
    }();

    // The per-row scalars are the caller's (RowWeights): the gradient adds
    // A_r^T (g y_r), the Hessian A_r^T (iso I + rank y_r y_r^T) A_r. The
    // primal barrier's are 2 / s, 2 / s, 4 / s^2 (barrier_weights).
    template <class Weights>
    static void grad_hess(const ConstraintRows& a, const std::vector<double>& y, Weights&& weights,
                          std::vector<double>& grad, BandMatrix& k) {
        grad.assign(a.vars() * D, 0.0);
        // Per run of up to `chunk` rows of a span two passes: the rows' w w^T
        // and M_r, then the sums S_cd pair by pair, whose NV vectors then
        // stay in registers (all of them at once do not fit and would go
        // through memory every row). Each sum still adds its rows in order,
        // as one pass would: the same bits.
        constexpr std::size_t chunk = 64;  // 24 KB of stack at p = 7, D = 3
        v2 mm[NM][chunk];                  // M_r(c, d) in both lanes
        v2 ww[chunk][NV];
        for (std::size_t sp = 0; sp < a.spans(); ++sp) {
            const std::size_t k0 = a.knot_index(sp) - P;
            const double* e = a.extraction(sp);
            const double* t = a.row_table(sp);
            const std::size_t r0 = a.span_begin(sp), rn = a.span_end(sp) - r0;
            v2 ev[P1][PV];
            extraction_vectors(e, ev);
            double b[P1 * D] = {};
            v2 bv[P1] = {};  // D = 2: b as one vector per Bezier point
            alignas(16) double sums[NM * 2 * NV] = {};  // S_cd, vector w of pair pr at 2 (pr NV + w)
            for (std::size_t l0 = 0; l0 < rn; l0 += chunk) {
                const std::size_t ln = std::min(chunk, rn - l0);
                for (std::size_t l = 0; l < ln; ++l) {
                    const double* tw = &t[(l0 + l) * P1 * 2];  // each weight twice
                    const double* yr = &y[(r0 + l0 + l) * D];
                    double nn = 0.0;
                    for (std::size_t c = 0; c < D; ++c) nn += yr[c] * yr[c];
                    const RowWeights rw = weights(r0 + l0 + l, nn);
                    if constexpr (D == 2) {
                        const v2 gy = rw.g * load2(yr);
                        for (std::size_t q = 0; q < P1; ++q) bv[q] += load2(&tw[2 * q]) * gy;
                    } else {
                        for (std::size_t q = 0; q < P1; ++q)
                            for (std::size_t c = 0; c < D; ++c) b[q * D + c] += tw[2 * q] * (rw.g * yr[c]);
                    }
                    for (std::size_t c = 0; c < D; ++c)
                        for (std::size_t d = c; d < D; ++d) {
                            const double m = rw.rank * yr[c] * yr[d] + (c == d ? rw.iso : 0.0);
                            mm[pair(c, d)][l] = v2{m, m};
                        }
                    // w = E^T t_r (row q of E the weights of the control
                    // points in Bezier point q), in the order of a dot product.
                    v2 wv[PV];
                    for (std::size_t j = 0; j < PV; ++j) wv[j] = load2(&tw[0]) * ev[0][j];
                    for (std::size_t q = 1; q < P1; ++q)
                        for (std::size_t j = 0; j < PV; ++j) wv[j] += load2(&tw[2 * q]) * ev[q][j];
                    v2* wr = ww[l];
#pragma GCC unroll 40
                    for (std::size_t v = 0; v < NV; ++v) {
                        constexpr auto& lh = products.lhs;
                        constexpr auto& rh = products.rhs;
                        const v2 x{wv[lh[2 * v] / 2][lh[2 * v] % 2], wv[lh[2 * v + 1] / 2][lh[2 * v + 1] % 2]};
                        const v2 z{wv[rh[2 * v] / 2][rh[2 * v] % 2], wv[rh[2 * v + 1] / 2][rh[2 * v + 1] % 2]};
                        wr[v] = x * z;
                    }
                }
                // All pairs in one loop when their sums fit the 16 SSE
                // registers (D = 2, p <= 3): one pass over the rows, not NM.
                constexpr std::size_t group = NM * NV <= 15 ? NM : 1;
                for (std::size_t p0 = 0; p0 < NM; p0 += group) {
                    v2 acc[group][NV];
                    for (std::size_t g = 0; g < group; ++g)
                        for (std::size_t w = 0; w < NV; ++w) acc[g][w] = load2(&sums[2 * ((p0 + g) * NV + w)]);
                    for (std::size_t l = 0; l < ln; ++l)
                        for (std::size_t g = 0; g < group; ++g) {
                            const v2 m = mm[p0 + g][l];
                            for (std::size_t w = 0; w < NV; ++w) acc[g][w] += m * ww[l][w];
                        }
                    for (std::size_t g = 0; g < group; ++g)
                        std::memcpy(&sums[2 * (p0 + g) * NV], acc[g], sizeof acc[g]);
                }
            }
            double* kr = &k.a[k0 * D * (BW + 1)];
            std::size_t n = 0;
#pragma GCC unroll 64
            for (std::size_t i = 0; i < LD; ++i)
#pragma GCC unroll 64
                for (std::size_t j = 0; j <= i; ++j, ++n) kr[i * (BW + 1) + i - j] += sums[block_source[n]];
            // grad += E^T b, each entry adding its terms in the order of i.
            if constexpr (D == 2) {
                for (std::size_t j = 0; j < P1; ++j) {
                    v2 g = load2(&grad[(k0 + j) * D]);
                    for (std::size_t i = 0; i < P1; ++i) g += e[i * P1 + j] * bv[i];
                    std::memcpy(&grad[(k0 + j) * D], &g, sizeof g);
                }
            } else {
                for (std::size_t i = 0; i < P1; ++i)
                    for (std::size_t j = 0; j < P1; ++j)
                        for (std::size_t c = 0; c < D; ++c) grad[(k0 + j) * D + c] += e[i * P1 + j] * b[i * D + c];
            }
        }
    }

    // Row j of the band LDL^T (linalg/band_matrix.hpp) with the bandwidth
    // fixed (j >= BW: every loop bound fixed). w[m] keeps L(j, j - m) D(j - m)
    // of the row being factored, so each inner term is one multiply-add: not
    // BandLdlt's order of operations, hence a variant of it, not a call.
    template <bool Interior>
    static double eliminate(double* lj, std::size_t j) {
        double w[BW + 1] = {};
        double d = lj[0];
        const std::size_t top = Interior ? BW : std::min(BW, j);
#pragma GCC unroll 24
        for (std::size_t kk = top; kk >= 1; --kk) {
            const double* lc = lj - kk * (BW + 1);
            double v = lj[kk];
#pragma GCC unroll 24
            for (std::size_t m = kk + 1; m <= top; ++m) v -= w[m] * lc[m - kk];
            w[kk] = v;
            lj[kk] = v / lc[0];
            d -= lj[kk] * v;
        }
        return d;
    }

    // The factorization of k in place (L below the diagonal, D on it).
    static void factor(BandMatrix& l) {
        if (const auto j = try_factor(l)) {
            throw SolverFailure(fmt::format("pivot {} of the optimizer's system is {}, expected > 0", *j,
                                            l.a[*j * (BW + 1)]));
        }
    }

    // The same, telling the first pivot that is not positive (left in place)
    // instead of throwing.
    static std::optional<std::size_t> try_factor(BandMatrix& l) {
        for (std::size_t j = 0; j < l.n; ++j) {
            double* lj = &l.a[j * (BW + 1)];
            double d = j >= BW ? eliminate<true>(lj, j) : eliminate<false>(lj, j);
            // A pivot lost to cancellation: a row of D almost on the sphere
            // puts 4 y y^T / s^2 (1e25 at s = 1e-14 R^2 on the noisy 10^4
            // path) beside entries of order t H, and elimination subtracts
            // two such numbers. A tiny pivot there makes the next multipliers
            // overflow and the step NaN, which would end the centring as if
            // centred. A huge pivot instead drops that direction from
            // the step (Wright, SIAM J. Optim. 9(4) 1999, for LP interior
            // points): the step stays finite and the next one sees the row.
            const double diag = lj[0];
            if (diag > 0.0 && !(d > 1e-14 * diag)) d = 1e64 * diag;
            lj[0] = d;
            if (!(d > 0.0)) return j;
        }
        return std::nullopt;
    }

    // BandLdlt::solve(b, 1) with the bandwidth fixed (and fixed loop bounds
    // away from the ends). Each row sums from its farthest entry to its
    // nearest, so that only the last multiply-add waits for the entry solved
    // just before (nearest first would chain all BW of them).
    static void solve(const BandMatrix& l, std::vector<double>& b) {
        const std::size_t n = l.n;
        const double* la = l.a.data();
        double* x = b.data();
        for (std::size_t i = 0; i < n; ++i) {
            const double* li = &la[i * (BW + 1)];
            double v = x[i];
            if (i >= BW)
                for (std::size_t kk = BW; kk >= 1; --kk) v -= li[kk] * x[i - kk];
            else
                for (std::size_t kk = 1; kk <= i; ++kk) v -= li[kk] * x[i - kk];
            x[i] = v;
        }
        for (std::size_t i = 0; i < n; ++i) x[i] /= la[i * (BW + 1)];
        for (std::size_t i = n; i-- > 0;) {
            double v = x[i];
            if (i + BW < n)
                for (std::size_t kk = BW; kk >= 1; --kk) v -= la[(i + kk) * (BW + 1) + kk] * x[i + kk];
            else
                for (std::size_t kk = 1; i + kk < n; ++kk) v -= la[(i + kk) * (BW + 1) + kk] * x[i + kk];
            x[i] = v;
        }
    }
};

// k = t H on interleaved coordinates: h is one n x n block per coordinate,
// or (interleaved) the whole (n dim) x (n dim) matrix.
// Row by row, each row zeroed and written at once (one sweep of k, which is
// 128 MB at 10^6 points in 2-D, instead of a fill and then a second pass).
void fill_scaled(BandMatrix& k, const BandMatrix& h, double t, bool interleaved, std::size_t dim) {
    const std::size_t w = k.bw + 1;
    if (interleaved) {
        for (std::size_t i = 0; i < k.n; ++i) {
            double* row = &k.a[i * w];
            std::fill_n(row, w, 0.0);
            for (std::size_t b = 0; b <= h.bw && b <= i; ++b) row[b] = t * h.at(i, b);
        }
    } else {
        for (std::size_t i = 0; i < h.n; ++i)
            for (std::size_t c = 0; c < dim; ++c) {
                double* row = &k.a[(i * dim + c) * w];
                std::fill_n(row, w, 0.0);
                for (std::size_t b = 0; b <= h.bw && b <= i; ++b) row[b * dim] = t * h.at(i, b);
            }
    }
}

// The fixed coordinates are not variables: their rows and columns of k
// become those of the identity (with a zero right-hand side, a zero step).
void pin_fixed(BandMatrix& k, const std::vector<char>& fixed, std::size_t dim) {
    const std::size_t nd = k.n;
    for (std::size_t i = 0; i < fixed.size(); ++i) {
        if (!fixed[i]) continue;
        for (std::size_t c = 0; c < dim; ++c) {
            const std::size_t q = i * dim + c;
            for (std::size_t b = 1; b <= k.bw; ++b) {
                if (b <= q) k.at(q, b) = 0.0;
                if (q + b < nd) k.at(q + b, b) = 0.0;
            }
            k.at(q, 0) = 1.0;
        }
    }
}

template <std::size_t P, std::size_t D>
AdmmOutcome barrier_impl(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                         const ConstraintRows& a, const AdmmSettings& st, std::vector<double>& x, double& t,
                         BarrierWorkspace& work) {
    using K = Kernel<P, D>;
    constexpr std::size_t dim = D;
    // h: one n x n block per coordinate, or (h_interleaved) the whole
    // (n dim) x (n dim) matrix on interleaved coordinates.
    const std::size_t hd_dim = st.h_interleaved ? 1 : dim;
    const std::size_t n = st.h_interleaved ? h.n / dim : h.n, m = a.rows();
    const std::size_t nd = n * dim;
    const double r2 = st.radius * st.radius;
    AdmmOutcome out;
    if (x.size() != nd) x.assign(nd, 0.0);
    const double e0 = st.energy_offset;
    if (!(e0 > 0.0)) {
        work.y.clear();  // the caller reads y as A x of these rows when it holds them
        out.converged = true;
        return out;
    }
    // Every buffer lives across the Newton steps (one band matrix, factored
    // in place); nothing is allocated per step.
    std::vector<double>&y = work.y, &ad = work.ad, &hx = work.hx, &grad = work.grad, &dx = work.dx, &hd = work.hd;
    dx.resize(nd);
    K::apply(a, x, y);
    h.multiply(x, hx, hd_dim);
    double f = 0.0;
    for (std::size_t i = 0; i < nd; ++i) f += x[i] * (0.5 * hx[i] + g[i]);
    // Initial t: the gap bound m / t starts at E(0) / 2, the energy scale.
    if (t <= 0.0) t = static_cast<double>(m) / (0.5 * e0);
    constexpr std::size_t bw = K::BW;
    BandMatrix& k = work.k;
    if (k.n != nd || k.bw != bw) k = BandMatrix(nd, bw);
    const double newton_done = centring_tol(m);
    const double growth = barrier_growth;
    int centrings = 0;
    double phi = 0.0;
    if (!K::barrier(y, nullptr, 0.0, r2, phi)) return out;  // not strictly feasible: the caller starts from x = 0
    int steps = 0;
    while (true) {
        for (int inner = 0; inner < 100 && steps < st.max_iterations; ++inner) {
            // Gradient t (H x + g) + A^T (2 y / s) and the Hessian t H + the
            // barrier's (Kernel::grad_hess).
            fill_scaled(k, h, t, st.h_interleaved, dim);
            K::grad_hess(a, y, BarrierWeights{r2}, grad, k);
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t c = 0; c < dim; ++c) {
                    const std::size_t q = i * dim + c;
                    grad[q] = fixed[i] ? 0.0 : grad[q] + t * (hx[q] + g[q]);
                }
            pin_fixed(k, fixed, dim);
            K::factor(k);
            std::copy(grad.begin(), grad.end(), dx.begin());
            K::solve(k, dx);
            double lambda2 = 0.0;
            for (std::size_t i = 0; i < nd; ++i) lambda2 += grad[i] * dx[i], dx[i] = -dx[i];
            ++steps;
            if (!std::isfinite(lambda2)) {  // a step of no use: end the solve unconverged, not "centred"
                out.iterations = steps;
                return out;
            }
            if (0.5 * lambda2 <= newton_done) break;
            // Line search on F = t f + phi along dx, feasibility first.
            h.multiply(dx, hd, hd_dim);
            double fd = 0.0, dhd = 0.0;
            for (std::size_t i = 0; i < nd; ++i) fd += (hx[i] + g[i]) * dx[i], dhd += dx[i] * hd[i];
            // Largest step keeping every row inside the ball, then halving
            // (Armijo): one barrier sweep per step, usually, on the A dx
            // that max_step keeps.
            double alpha = K::max_step(a, y, dx.data(), r2, ad);
            double phi_new = 0.0;
            int bt = 0;
            for (; bt < max_backtracks; ++bt, alpha *= 0.5) {
                if (!K::barrier(y, ad.data(), alpha, r2, phi_new)) continue;
                const double f_new = f + alpha * fd + 0.5 * alpha * alpha * dhd;
                if (t * f_new + phi_new <= t * f + phi - armijo * alpha * lambda2) break;
            }
            if (bt == max_backtracks) break;  // no progress possible at this t
            for (std::size_t i = 0; i < nd; ++i) x[i] += alpha * dx[i], hx[i] += alpha * hd[i];
            for (std::size_t i = 0; i < y.size(); ++i) y[i] += alpha * ad[i];
            f += alpha * fd + 0.5 * alpha * alpha * dhd;
            phi = phi_new;
        }
        out.iterations = steps;
        const double energy = e0 + 2.0 * f;
        out.energy = energy;
        out.dual = 2.0 * static_cast<double>(m) / t / std::max(energy, 1e-8 * e0);
        if (out.dual <= st.eps_energy) {
            out.converged = true;
            break;
        }
        if (steps >= st.max_iterations) break;
        t *= growth;
        K::barrier(y, nullptr, 0.0, r2, phi);
        if (st.max_centrings > 0 && ++centrings >= st.max_centrings) break;
    }
    // Every iterate is strictly feasible: no primal residual.
    out.primal = 0.0;
    return out;
}

// The multipliers of rows whose span kept its pieces carry over a
// refinement. A refined span's contact force (the sum of its multipliers)
// stays, spread over its new rows by 1/s, so that the rows nearest the
// sphere carry it; lambda s = mu is the least (and a fresh start's value).
// Starting every refined row at mu / s would drop the active spans' force,
// and the next Newton steps would push through the band in tiny steps.
void carry_duals(const ConstraintRows& a, const std::vector<double>& y, std::size_t dim, double r2, double mu,
                 BarrierWorkspace& w) {
    const bool reuse = !w.lambda.empty() && w.lambda_pieces.size() == a.spans();
    if (reuse && w.lambda_pieces == a.all_pieces()) return;  // the same rows
    // Into the spare buffer, swapped in below: a refinement adds a few
    // percent of rows, and a fresh vector per refinement costs a quarter of
    // the page faults of a solve (tens of MB at 10^6 points).
    std::vector<double>& lambda = w.lambda_spare;
    reserve_large(lambda, a.rows(), true);
    lambda.resize(a.rows());
    for (std::size_t sp = 0; sp < a.spans(); ++sp) {
        const std::size_t r0 = a.span_begin(sp), r1 = a.span_end(sp);
        if (reuse && w.lambda_pieces[sp] == a.pieces(sp)) {
            std::copy_n(w.lambda.begin() + static_cast<long>(w.lambda_offsets[sp]), r1 - r0,
                        lambda.begin() + static_cast<long>(r0));
            continue;
        }
        double force = 0.0, inv_sum = 0.0;
        if (reuse) {
            const std::size_t o1 = sp + 1 < a.spans() ? w.lambda_offsets[sp + 1] : w.lambda.size();
            for (std::size_t r = w.lambda_offsets[sp]; r < o1; ++r) force += w.lambda[r];
        }
        for (std::size_t r = r0; r < r1; ++r) {
            double nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) nn += y[r * dim + c] * y[r * dim + c];
            lambda[r] = 1.0 / (r2 - nn);
            inv_sum += lambda[r];
        }
        for (std::size_t r = r0; r < r1; ++r) lambda[r] = std::max(mu * lambda[r], force * lambda[r] / inv_sum);
    }
    w.lambda.swap(lambda);
    w.lambda_pieces = a.all_pieces();
    w.lambda_offsets.resize(a.spans());
    for (std::size_t sp = 0; sp < a.spans(); ++sp) w.lambda_offsets[sp] = a.span_begin(sp);
}

// The same problem by a primal-dual barrier method (Nocedal & Wright,
// Numerical Optimization, 2nd ed., sec. 19.2-19.3; IPOPT's monotone mode):
// the rows' multipliers lambda_r are variables of their own instead of
// mu / s_r. The primal barrier ties them to the slack, so a row driven to
// within 1e-14 R^2 of its sphere by a long step carries a multiplier 1e14
// times too large and freezes its direction for dozens of steps: the noisy
// 10^5 path stops at energy 5.22 where this reaches 4.22. Newton on the
// barrier KKT conditions for a fixed mu, s_r = R^2 - |A_r x|^2 eliminated:
//   (H + sum A_r^T (2 lambda I + 4 (lambda / s) y y^T) A_r) dx
//       = -(H x + g + sum A_r^T (2 mu / s) y),
//   dlambda_r = (mu - lambda s + 2 lambda y . A_r dx) / s_r.
// The right-hand side is the primal barrier's gradient (t = 1 / mu), so
// rhs^T dx / mu is its Newton decrement and the same centring rule and
// growth apply; the step keeps every row strictly inside its ball (the
// exact quadratic, Kernel::step_lengths, 0.99 of the way) and lambda > 0 (0.99
// of the way), the two step lengths apart (one common length is blocked by
// whichever is shorter: twice the Newton steps). Not Mehrotra's
// predictor-corrector (a mu cut per step): the dual residual, nonlinear in
// lambda y, stays while mu falls, and the steps that follow are tiny.
// Stops on a certified duality gap: q(lambda') = min_x L(x, lambda') bounds
// f from below (weak duality) for any lambda' >= 0, at the price of two more
// factorizations of W = H + 2 sum lambda' A_r^T A_r (lambda' = lambda, and
// lambda with the rows far inside their ball dropped: dual_bound) once
// 2 m mu says the gap may be within certify_from of the rule.
template <std::size_t P, std::size_t D>
AdmmOutcome primal_dual_impl(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                             const ConstraintRows& a, const AdmmSettings& st, std::vector<double>& x, double& t,
                             BarrierWorkspace& work) {
    using K = Kernel<P, D>;
    constexpr std::size_t dim = D, bw = K::BW;
    const std::size_t hd_dim = st.h_interleaved ? 1 : dim;
    const std::size_t n = st.h_interleaved ? h.n / dim : h.n, m = a.rows();
    const std::size_t nd = n * dim;
    const double r2 = st.radius * st.radius;
    AdmmOutcome out;
    if (x.size() != nd) assign_large(x, nd, 0.0);
    const double e0 = st.energy_offset;
    if (!(e0 > 0.0) || m == 0) {
        work.y.clear();  // the caller reads y as A x of these rows when it holds them
        out.converged = true;
        return out;
    }
    std::vector<double>&y = work.y, &hx = work.hx, &grad = work.grad, &dx = work.dx, &hd = work.hd;
    std::vector<double>&rhs = work.rhs, &tmp = work.tmp;
    for (std::vector<double>* v : {&hx, &grad, &dx, &hd, &rhs, &tmp}) reserve_large(*v, nd, true);
    dx.resize(nd);
    rhs.resize(nd);
    K::apply(a, x, y);
    double phi = 0.0;
    if (!K::barrier(y, nullptr, 0.0, r2, phi)) return out;  // not strictly feasible: the caller starts from x = 0
    h.multiply(x, hx, hd_dim);
    double f = 0.0;
    for (std::size_t i = 0; i < nd; ++i) f += x[i] * (0.5 * hx[i] + g[i]);
    // A cold start's first mu is 1000x the primal barrier's: x = 0 is the
    // rows' analytic centre, so the first centre is then a few steps away
    // and each later one 5 or so: a quarter to a half fewer Newton steps on
    // the noisy benchmark paths. The primal barrier gains nothing from this.
    if (t <= 0.0) t = static_cast<double>(m) / (0.5 * e0) / 1000.0;
    double mu = 1.0 / t;
    carry_duals(a, y, dim, r2, mu, work);
    std::vector<double>& lambda = work.lambda;
    BandMatrix& k = work.k;
    if (k.n != nd || k.bw != bw) k = BandMatrix(nd, bw);
    auto mask = [&](std::vector<double>& v) {
        for (std::size_t i = 0; i < n; ++i)
            if (fixed[i])
                for (std::size_t c = 0; c < dim; ++c) v[i * dim + c] = 0.0;
    };
    // q(lambda') = -1/2 g^T W^-1 g - R^2 sum lambda', W = H + 2 sum lambda'_r
    // A_r^T A_r, the fixed coordinates pinned (they are not variables). W is
    // factored in k's storage: the next Newton step refills it anyway (one
    // band matrix less, 16 doubles per control point in 2-D). Any lambda' >= 0
    // bounds f from below (weak duality); lambda itself is loose because
    // every row far from its sphere still carries mu / s_r, R^2 mu / s_r in
    // all, which grows with the row count. With `prune` the rows with
    // s_r > R^2 / 2 (|y_r| < 0.71 R) get lambda'_r = 0, a bound 6-11x
    // tighter near the stop on the noisy paths. Pruning alone can be far
    // worse (W near singular where no row holds a span: -1e27), so the rule
    // takes the larger of the two.
    auto dual_bound = [&](bool prune) {
        BandMatrix& wm = k;
        auto kept = [&](double nn) { return !prune || r2 - nn <= 0.5 * r2; };
        fill_scaled(wm, h, 1.0, st.h_interleaved, dim);
        K::grad_hess(a, y, [&](std::size_t r, double nn) { return RowWeights{0.0, kept(nn) ? 2.0 * lambda[r] : 0.0, 0.0}; },
                     tmp, wm);
        pin_fixed(wm, fixed, dim);
        // Without the pruned rows W may be singular (a coordinate no energy
        // term and no kept row holds): no bound from it.
        if (K::try_factor(wm)) return -std::numeric_limits<double>::infinity();
        tmp.assign(g.begin(), g.end());
        mask(tmp);
        std::copy(tmp.begin(), tmp.end(), rhs.begin());
        K::solve(wm, tmp);
        double gwg = 0.0, lsum = 0.0;
        for (std::size_t i = 0; i < nd; ++i) gwg += rhs[i] * tmp[i];
        for (std::size_t r = 0; r < m; ++r) {
            double nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) nn += y[r * dim + c] * y[r * dim + c];
            if (kept(nn)) lsum += lambda[r];
        }
        const double q = -0.5 * gwg - r2 * lsum;
        return std::isfinite(q) ? q : -std::numeric_limits<double>::infinity();
    };
    const double newton_done = centring_tol(m);
    int steps = 0, centrings = 0;
    while (true) {
        for (int inner = 0; inner < 100 && steps < st.max_iterations; ++inner) {
            fill_scaled(k, h, 1.0, st.h_interleaved, dim);
            const double* lam = lambda.data();
            K::grad_hess(a, y,
                         [&](std::size_t r, double nn) {
                             const double s = r2 - nn;
                             return RowWeights{2.0 * mu / s, 2.0 * lam[r], 4.0 * lam[r] / s};
                         },
                         grad, k);
            pin_fixed(k, fixed, dim);
            K::factor(k);
            for (std::size_t i = 0; i < nd; ++i) rhs[i] = -(hx[i] + g[i] + grad[i]);
            mask(rhs);
            std::copy(rhs.begin(), rhs.end(), dx.begin());
            K::solve(k, dx);
            double dec = 0.0;
            for (std::size_t i = 0; i < nd; ++i) dec += rhs[i] * dx[i];
            dec /= mu;
            ++steps;
            if (!std::isfinite(dec)) {  // a step of no use: end the solve unconverged, not "centred"
                out.iterations = steps;
                return out;
            }
            // The two step lengths apart (see above), then the update.
            const auto [alpha_p, alpha_d] = K::step_lengths(a, y, dx.data(), lambda, mu, r2);
            K::step_update(a, y, dx.data(), lambda, mu, r2, alpha_p, alpha_d);
            h.multiply(dx, hd, hd_dim);
            double fd = 0.0, dhd = 0.0;
            for (std::size_t i = 0; i < nd; ++i) fd += (hx[i] + g[i]) * dx[i], dhd += dx[i] * hd[i];
            for (std::size_t i = 0; i < nd; ++i) x[i] += alpha_p * dx[i], hx[i] += alpha_p * hd[i];
            f += alpha_p * fd + 0.5 * alpha_p * alpha_p * dhd;
            if (0.5 * dec <= newton_done) break;
        }
        out.iterations = steps;
        const double energy = e0 + 2.0 * f;
        out.energy = energy;
        const double scale = std::max(energy, 1e-8 * e0);
        out.dual = 2.0 * static_cast<double>(m) * mu / scale;
        // 2 m mu overstates the gap (see dual_bound): the certified bound is
        // worth its factorizations from ten times the rule on. The pruned
        // bound first: it is the tighter one near the stop (the noisy 10^5
        // and 10^6 paths stop on it at its first evaluation), and when it
        // meets the rule the larger of the two does too, so the unpruned
        // one's factorization is spent only when the pruned bound fails.
        if (out.dual <= certify_from * st.eps_energy) {
            out.dual = 2.0 * (f - dual_bound(true)) / scale;
            if (out.dual > st.eps_energy) out.dual = std::min(out.dual, 2.0 * (f - dual_bound(false)) / scale);
            if (out.dual <= st.eps_energy) {
                out.converged = true;
                break;
            }
        }
        if (steps >= st.max_iterations) break;
        mu /= barrier_growth;
        if (st.max_centrings > 0 && ++centrings >= st.max_centrings) break;
    }
    t = 1.0 / mu;
    out.primal = 0.0;  // every iterate is strictly feasible
    return out;
}

template <std::size_t P, std::size_t D>
AdmmOutcome interior_point(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                           const ConstraintRows& a, const AdmmSettings& st, std::vector<double>& x, double& t,
                           BarrierWorkspace& work) {
    return st.primal_dual ? primal_dual_impl<P, D>(h, g, fixed, a, st, x, t, work)
                          : barrier_impl<P, D>(h, g, fixed, a, st, x, t, work);
}

// The degree as a compile-time constant for the per-row work (barrier_impl).
template <std::size_t Dim>
AdmmOutcome barrier_for_degree(std::size_t p, const BandMatrix& h, const std::vector<double>& g,
                               const std::vector<char>& fixed, const ConstraintRows& a, const AdmmSettings& st,
                               std::vector<double>& x, double& t, BarrierWorkspace& work) {
    switch (p) {
        case 1: return interior_point<1, Dim>(h, g, fixed, a, st, x, t, work);
        case 2: return interior_point<2, Dim>(h, g, fixed, a, st, x, t, work);
        case 3: return interior_point<3, Dim>(h, g, fixed, a, st, x, t, work);
        case 4: return interior_point<4, Dim>(h, g, fixed, a, st, x, t, work);
        case 5: return interior_point<5, Dim>(h, g, fixed, a, st, x, t, work);
        case 6: return interior_point<6, Dim>(h, g, fixed, a, st, x, t, work);
        default: return interior_point<7, Dim>(h, g, fixed, a, st, x, t, work);
    }
}

}  // namespace

AdmmOutcome barrier_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                          const ConstraintRows& a, std::size_t dim, const AdmmSettings& st,
                          std::vector<double>& x, double& t, BarrierWorkspace& work) {
    const std::size_t p = a.degree();
    if (dim == 3) return barrier_for_degree<3>(p, h, g, fixed, a, st, x, t, work);
    return barrier_for_degree<2>(p, h, g, fixed, a, st, x, t, work);
}

}  // namespace tpsmooth::smooth::detail
