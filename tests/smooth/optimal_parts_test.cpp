// The optimizer's building blocks against second methods: the banded energy
// against dense quadrature of |Q''|^2, the Bezier extraction against
// to_bezier(), the subdivision table against Bezier::split, the banded LDL^T
// against Eigen's dense LDL^T, and the constraint map against its transpose.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "smooth/optimal_parts.hpp"

namespace {

using namespace tpsmooth;
using namespace tpsmooth::smooth::detail;

BSpline random_spline(int degree, std::size_t n, unsigned seed, int dim = 2) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> c(-2.0, 2.0), gap(0.3, 2.0);
    std::vector<double> interior;
    double t = 0.0;
    for (std::size_t i = 0; i + static_cast<std::size_t>(degree) + 1 < n; ++i) interior.push_back(t += gap(rng));
    std::vector<Vec3> pts(n);
    for (auto& p : pts) p = Vec3(c(rng), c(rng), dim == 3 ? c(rng) : 0.0);
    return BSpline(degree, clamped_knots(degree, -0.5, t + gap(rng), interior), pts, dim);
}

// Composite Simpson with 400 panels per span of |Q^(r)(t)|^2: a second method.
double dense_energy(const BSpline& s) {
    const int r = std::min(2, s.degree());
    const auto b = s.breakpoints();
    double e = 0.0;
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
        const int m = 400;
        const double h = (b[i + 1] - b[i]) / m;
        for (int j = 0; j <= m; ++j) {
            // Inside the span: derivatives are one-sided at the knots.
            const double t = std::clamp(b[i] + j * h, b[i] + 1e-12, b[i + 1] - 1e-12);
            const double w = (j == 0 || j == m) ? 1.0 : (j % 2 ? 4.0 : 2.0);
            e += w * h / 3.0 * s.derivative_at(t, r).squaredNorm();
        }
    }
    return e;
}

TEST(OptimalParts, EnergyIsExactQuadrature) {
    for (int degree = 1; degree <= 5; ++degree) {
        // Given random splines of every degree; when the energy is taken by
        // Gauss nodes; then it equals dense Simpson (Simpson error ~ h^4, well below 1e-7 here).
        const BSpline s = random_spline(degree, 9, 10u + static_cast<unsigned>(degree));
        const double exact = bending_energy(s);
        EXPECT_NEAR(exact, dense_energy(s), 1e-7 * exact) << "degree " << degree;
    }
}

TEST(OptimalParts, EnergyIsTranslationInvariantFarFromTheOrigin) {
    // Given a random cubic and the same cubic moved 10^6 mm away (a long
    // path's far end); when the energy is taken; then they agree to 1e-9
    // relative (moving the points rounds them to 1.2e-10 mm: ~7e-11 here).
    // Summing h_ij P_i . P_j on the raw points cancels terms of ~10^12
    // against a result of ~10^2 and missed by 1.8e-4 relative.
    const BSpline s = random_spline(3, 12, 21);
    std::vector<Vec3> moved = s.control_points();
    for (auto& p : moved) p += Vec3(1e6, -1e6, 0.0);
    const double near = bending_energy(s);
    EXPECT_NEAR(bending_energy(s.with_control_points(moved)), near, 1e-9 * near);
    EXPECT_NEAR(near, dense_energy(s), 1e-7 * near);
}

TEST(OptimalParts, ExtractionMatchesToBezier) {
    const BSpline s = random_spline(3, 10, 3);
    const auto segs = s.to_bezier();
    const auto spans = nonempty_spans(s);
    ASSERT_EQ(spans.size(), segs.size());
    for (std::size_t q = 0; q < spans.size(); ++q) {
        const auto e = bezier_extraction(s, spans[q]);
        for (std::size_t i = 0; i <= 3; ++i) {
            Vec3 v = Vec3::Zero();
            for (std::size_t j = 0; j <= 3; ++j) v += e[i * 4 + j] * s.control_points()[spans[q] - 3 + j];
            EXPECT_LT((v - segs[q].points[i]).norm(), 1e-12);
        }
    }
}

TEST(OptimalParts, SubdivisionTableMatchesSplit) {
    // Given a quartic Bezier; when cut into 4 pieces by the table and by two
    // rounds of split(0.5); then the control points agree.
    Bezier b{{Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, -1, 0), Vec3(4, 1, 0), Vec3(5, 0, 0)}, 0.0, 1.0};
    const auto t = subdivision_table(4, 4);
    const auto [l, r] = b.split(0.5);
    const auto [ll, lr] = l.split(0.5);
    const auto [rl, rr] = r.split(0.5);
    const Bezier pieces[4] = {ll, lr, rl, rr};
    for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i <= 4; ++i) {
            Vec3 v = Vec3::Zero();
            for (std::size_t c = 0; c <= 4; ++c) v += t[(j * 5 + i) * 5 + c] * b.points[c];
            EXPECT_LT((v - pieces[j].points[i]).norm(), 1e-13) << j << " " << i;
        }
}

TEST(OptimalParts, BandLdltSolvesLikeDense) {
    const std::size_t n = 30, bw = 3;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    BandMatrix a(n, bw);
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 1; k <= bw && k <= i; ++k) {
            const double x = v(rng);
            a.at(i, k) = x;
            dense(static_cast<long>(i), static_cast<long>(i - k)) = dense(static_cast<long>(i - k), static_cast<long>(i)) = x;
        }
    for (std::size_t i = 0; i < n; ++i) a.at(i, 0) = dense(static_cast<long>(i), static_cast<long>(i)) = 8.0;  // diagonally dominant
    std::vector<double> b(n * 2);
    for (double& x : b) x = v(rng);
    std::vector<double> ax;
    a.multiply(b, ax, 2);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>> bm(b.data(), static_cast<long>(n), 2);
    Eigen::MatrixXd dense_ax = dense * bm;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < 2; ++c) EXPECT_NEAR(ax[i * 2 + c], dense_ax(static_cast<long>(i), static_cast<long>(c)), 1e-12);
    Eigen::MatrixXd want = dense.ldlt().solve(Eigen::MatrixXd(bm));
    BandLdlt(a).solve(b, 2);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < 2; ++c) EXPECT_NEAR(b[i * 2 + c], want(static_cast<long>(i), static_cast<long>(c)), 1e-12);
}

TEST(OptimalParts, BandLdltRejectsIndefinite) {
    BandMatrix a(2, 1);
    a.at(0, 0) = 1.0;
    a.at(1, 0) = 1.0;
    a.at(1, 1) = 2.0;  // det = 1 - 4 < 0
    EXPECT_THROW(BandLdlt{a}, SolverFailure);
}

TEST(OptimalParts, ConstraintRowsArePointsOfDAndTransposeIsAdjoint) {
    const BSpline d = random_spline(3, 12, 8, 3);
    const std::size_t spans = nonempty_spans(d).size();
    std::vector<int> pieces(spans, 2);
    pieces[3] = 8;
    const ConstraintRows rows(d, pieces);
    EXPECT_EQ(rows.rows(), (spans - 1) * 6 + 24 + 1);  // M p per span, the last point once more
    std::vector<double> x(d.size() * 3), y;
    for (std::size_t i = 0; i < d.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) x[i * 3 + c] = d.control_points()[i][static_cast<long>(c)];
    rows.apply(x, y, 3);
    // Row 0 of every span is D at the span's start (end interpolation of Bezier pieces).
    const auto& u = d.knots();
    for (std::size_t s = 0; s < spans; ++s) {
        const Vec3 p = d.eval(u[rows.knot_index(s)]);
        const std::size_t r = rows.span_begin(s);
        EXPECT_LT((Vec3(y[r * 3], y[r * 3 + 1], y[r * 3 + 2]) - p).norm(), 1e-12);
    }
    // <A x, w> = <x, A^T w> for a random w.
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    std::vector<double> w(y.size()), atw;
    for (double& e : w) e = v(rng);
    rows.apply_transpose(w, atw, 3);
    double lhs = 0.0, rhs = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) lhs += y[i] * w[i];
    for (std::size_t i = 0; i < x.size(); ++i) rhs += x[i] * atw[i];
    EXPECT_NEAR(lhs, rhs, 1e-11 * std::abs(lhs) + 1e-12);
    // A^T A in band form equals the sum of outer products of the rows.
    BandMatrix ata(d.size(), 3);
    rows.add_gram(ata, 1.0);
    std::vector<double> atax, atay;
    ata.multiply(x, atax, 3);
    rows.apply_transpose(y, atay, 3);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(atax[i], atay[i], 1e-10 * (1.0 + std::abs(atay[i])));
}

TEST(OptimalParts, RowTableGivesEachRowsWeightsTwice) {
    // Given a quadratic D cut into 1, 2 and 8 pieces per span (the last span
    // has one row more); when each row's weights are read from row_table;
    // then both lanes are equal, the weights through the extraction are
    // row_weights' (piece_table by division), and the first row of each
    // piece, and the very last row, is D itself at the piece's start (end)
    // (end interpolation of Bezier pieces, a second method).
    const BSpline d = random_spline(2, 9, 4);
    const std::size_t spans = nonempty_spans(d).size();
    std::vector<int> pieces(spans, 2);
    pieces[1] = 1;
    pieces[spans - 1] = 8;
    const ConstraintRows rows(d, pieces);
    const auto& u = d.knots();
    for (std::size_t s = 0; s < spans; ++s) {
        const double* t = rows.row_table(s);
        const double* e = rows.extraction(s);
        const std::size_t k0 = rows.knot_index(s) - 2, n = rows.span_end(s) - rows.span_begin(s);
        ASSERT_EQ(n, static_cast<std::size_t>(pieces[s]) * 2 + (s + 1 == spans ? 1 : 0));
        for (std::size_t l = 0; l < n; ++l) {
            double w[3], ref[3];
            for (std::size_t c = 0; c < 3; ++c) {
                EXPECT_EQ(t[(l * 3 + c) * 2], t[(l * 3 + c) * 2 + 1]) << s << " " << l;
                w[c] = 0.0;
                for (std::size_t a = 0; a < 3; ++a) w[c] += t[(l * 3 + a) * 2] * e[a * 3 + c];
            }
            rows.row_weights(s, l, ref);
            for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(w[c], ref[c]) << s << " " << l << " " << c;
            if (l % 2 != 0) continue;  // p = 2: even rows start a piece, or end the last span
            const double f = static_cast<double>(l) / static_cast<double>(2 * pieces[s]);
            const Vec3 p = d.eval(std::min(u[k0 + 2] + f * (u[k0 + 3] - u[k0 + 2]), u[k0 + 3]));
            Vec3 q = Vec3::Zero();
            for (std::size_t c = 0; c < 3; ++c) q += w[c] * d.control_points()[k0 + c];
            EXPECT_LT((q - p).norm(), 1e-12) << s << " " << l;
        }
    }
}

TEST(OptimalParts, RefinedRowsShareTheExtractionAndEqualFreshRows) {
    // Given rows built from a spline and the same spans re-cut from them
    // (what the adaptive refinement does); then both give the same points
    // of D, the same as Bezier::split of the span's segment (a second method).
    const BSpline d = random_spline(3, 10, 21);
    const std::size_t spans = nonempty_spans(d).size();
    const ConstraintRows coarse(d, std::vector<int>(spans, 4));
    std::vector<int> pieces(spans, 4);
    pieces[2] = 16;
    const ConstraintRows fresh(d, pieces), recut(coarse, pieces);
    ASSERT_EQ(recut.rows(), fresh.rows());
    std::vector<double> x(d.size() * 2), yf, yr;
    for (std::size_t i = 0; i < d.size(); ++i)
        for (std::size_t c = 0; c < 2; ++c) x[i * 2 + c] = d.control_points()[i][static_cast<long>(c)];
    fresh.apply(x, yf, 2);
    recut.apply(x, yr, 2);
    EXPECT_EQ(yf, yr);
    // Span 2 cut into 16: the first point of its piece 1 is the spline at a + (b - a) / 16.
    const auto& u = d.knots();
    const std::size_t k = recut.knot_index(2);
    const Vec3 p = d.eval(u[k] + (u[k + 1] - u[k]) / 16.0);
    std::vector<double> span(recut.span_end(2) - recut.span_begin(2));
    std::vector<double> rows_of_span((64 * 3 + 1) * 2);
    recut.span_rows(2, x, 2, rows_of_span.data());
    EXPECT_LT((Vec3(rows_of_span[3 * 2], rows_of_span[3 * 2 + 1], 0.0) - p).norm(), 1e-12);
    for (std::size_t l = 0; l < span.size() * 2; ++l)
        EXPECT_EQ(rows_of_span[l], yr[recut.span_begin(2) * 2 + l]);
}

TEST(OptimalParts, FirstAndSecondDerivativesFromOneTable) {
    // Given splines of degree 1..7; when both derivative orders come from one
    // table; then they are the single-order values bit for bit, and the
    // weights reproduce the spline's own derivatives (a second method).
    for (int degree = 1; degree <= 7; ++degree) {
        const BSpline s = random_spline(degree, 12, 40u + static_cast<unsigned>(degree));
        const auto p = static_cast<std::size_t>(degree);
        for (const std::size_t k : nonempty_spans(s)) {
            const double t = 0.3 * s.knots()[k] + 0.7 * s.knots()[k + 1];
            const auto [d1, d2] = basis_derivatives_12(s.knots(), k, p, t);
            EXPECT_EQ(d1, basis_derivatives(s.knots(), k, p, t, 1));
            if (degree >= 2) {
                EXPECT_EQ(d2, basis_derivatives(s.knots(), k, p, t, 2));
            }
            Vec3 v1 = Vec3::Zero(), v2 = Vec3::Zero();
            for (std::size_t a = 0; a <= p; ++a) {
                v1 += d1[a] * s.control_points()[k - p + a];
                v2 += d2[a] * s.control_points()[k - p + a];
            }
            EXPECT_LT((v1 - s.derivative_at(t, 1)).norm(), 1e-9 * (1.0 + v1.norm())) << degree;
            if (degree >= 2) {
                EXPECT_LT((v2 - s.derivative_at(t, 2)).norm(), 1e-9 * (1.0 + v2.norm())) << degree;
            }
        }
    }
}

TEST(OptimalParts, SampleCurvatureMatchesTheSplinesOwnCurvature) {
    // kappa from the sample weights against |Q' x Q''| / |Q'|^3 evaluated
    // by the spline itself (de Boor), in 2-D and 3-D.
    for (const int dim : {2, 3}) {
        const BSpline s = random_spline(3, 12, 7u + static_cast<unsigned>(dim), dim);
        const auto cs = curvature_samples(s, 5);
        std::vector<double> q(s.size() * static_cast<std::size_t>(dim));
        for (std::size_t i = 0; i < s.size(); ++i)
            for (int c = 0; c < dim; ++c) q[i * static_cast<std::size_t>(dim) + static_cast<std::size_t>(c)] = s.control_points()[i][c];
        const auto k = curvature_samples(s, 5).first.size();
        EXPECT_EQ(k, nonempty_spans(s).size() * 10 + 1);
        const auto kappa = sample_curvature(cs, q, static_cast<std::size_t>(dim));
        // The last sample is the end point; the first is at the start.
        for (const double t : {s.t_min(), s.t_max()}) {
            const auto d = s.derivatives(t, 2);
            const double expect = d[1].cross(d[2]).norm() / std::pow(d[1].norm(), 3);
            EXPECT_NEAR(t == s.t_min() ? kappa.front() : kappa.back(), expect, 1e-9 * (1.0 + expect));
        }
    }
}

TEST(OptimalParts, CurvatureModelIsTheLinearizedReweightedSum) {
    // model(q + e d) = value + 2 e b^T d + e^2 d^T h d against the exact
    // sum_j c_j kappa_j(q + e d)^2 (c_j frozen at q): equal at e = 0 and to
    // first order in e (the error of the linearization is O(e^2)).
    const BSpline s = random_spline(3, 10, 3u, 2);
    const std::size_t dim = 2, n = s.size();
    const auto cs = curvature_samples(s, 5);
    std::vector<double> q(n * dim), d(n * dim);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < dim; ++c) q[i * dim + c] = s.control_points()[i][static_cast<long>(c)], d[i * dim + c] = u(rng);
    const double floor = 0.05;
    const auto m = curvature_model(cs, q, n, dim, floor);
    const auto k0 = sample_curvature(cs, q, dim);
    double value = 0.0;
    for (const double k : k0) value += k * k / std::max(k, floor);
    EXPECT_NEAR(m.value, value, 1e-12 * value);
    auto exact = [&](double e) {
        std::vector<double> qe(q);
        for (std::size_t i = 0; i < qe.size(); ++i) qe[i] += e * d[i];
        const auto k = sample_curvature(cs, qe, dim);
        double v = 0.0;
        for (std::size_t j = 0; j < k.size(); ++j) v += k[j] * k[j] / std::max(k0[j], floor);
        return v;
    };
    std::vector<double> hd;
    m.h.multiply(d, hd, 1);
    double bd = 0.0, dhd = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) bd += m.b[i] * d[i], dhd += d[i] * hd[i];
    for (const double e : {1e-3, 1e-4}) {
        const double model = m.value + 2.0 * e * bd + e * e * dhd;
        // The difference is second order: it falls 100x when e falls 10x.
        EXPECT_LT(std::abs(model - exact(e)), 50.0 * e * e * (1.0 + std::abs(dhd) + value)) << "e " << e;
    }
    // First order: (exact(e) - exact(-e)) / 2e -> 2 b^T d.
    const double e = 1e-5;
    EXPECT_NEAR((exact(e) - exact(-e)) / (2.0 * e), 2.0 * bd, 1e-5 * (1.0 + std::abs(bd)));
}

}  // namespace
