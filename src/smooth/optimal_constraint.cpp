// The constraint of the optimizer: control points of D's Bezier segments,
// subdivided, as linear functions of the displacements Delta. Each must lie
// in the ball of radius R; then the convex hull of every piece does, and so
// does D (section 2.2): a feasible point is already a proof.
#include <array>
#include <bit>

#include <fmt/core.h>

#include "detail/large_buffer.hpp"
#include "tpsmooth/error.hpp"
#include "smooth/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {
constexpr std::size_t max_p1 = static_cast<std::size_t>(max_degree) + 1;
constexpr int max_log_pieces = 6;
}  // namespace

ConstraintRows::ConstraintRows(const BSpline& basis, std::vector<int> pieces)
    : p_(static_cast<std::size_t>(basis.degree())),
      vars_(basis.size()),
      spans_(nonempty_spans(basis)),
      pieces_(std::move(pieces)) {
    const std::size_t q = (p_ + 1) * (p_ + 1);
    auto e = std::make_shared<std::vector<double>>();
    tpsmooth::detail::assign_large(*e, spans_.size() * q, 0.0);
    for (std::size_t s = 0; s < spans_.size(); ++s) bezier_extraction(basis, spans_[s], &(*e)[s * q]);
    extraction_ = std::move(e);
    set_pieces();
}

ConstraintRows::ConstraintRows(const ConstraintRows& base, std::vector<int> pieces)
    : p_(base.p_),
      vars_(base.vars_),
      spans_(tpsmooth::detail::copy_large(base.spans_)),
      pieces_(std::move(pieces)),
      extraction_(base.extraction_) {
    set_pieces();
}

void ConstraintRows::set_pieces() {
    if (pieces_.size() != spans_.size())
        throw InvalidArgument(fmt::format("{} piece counts for {} spans, expected one per span", pieces_.size(),
                                          spans_.size()));
    tables_.assign(max_log_pieces + 1, {});
    row_tables_.assign(max_log_pieces + 1, {});
    tpsmooth::detail::assign_large(offset_, spans_.size() + 1, std::size_t{0});
    for (std::size_t s = 0; s < spans_.size(); ++s) {
        const int m = pieces_[s];
        if (m < 1 || !std::has_single_bit(static_cast<unsigned>(m)) || std::bit_width(static_cast<unsigned>(m)) > max_log_pieces + 1)
            throw InvalidArgument(fmt::format("{} pieces in span {}, expected a power of two <= 64", m, s));
        const auto log_m = static_cast<std::size_t>(std::bit_width(static_cast<unsigned>(m)) - 1);
        auto& t = tables_[log_m];
        if (t.empty()) {
            t = subdivision_table(static_cast<int>(p_), m);
            row_tables_[log_m] = rows_of_table(p_, m, t);
        }
        offset_[s + 1] = offset_[s] + static_cast<std::size_t>(m) * p_ + (s + 1 == spans_.size() ? 1 : 0);
    }
}

const std::vector<double>& ConstraintRows::table(int m) const {
    return tables_[static_cast<std::size_t>(std::bit_width(static_cast<unsigned>(m)) - 1)];
}

const std::vector<double>& ConstraintRows::row_table_of(int m) const {
    return row_tables_[static_cast<std::size_t>(std::bit_width(static_cast<unsigned>(m)) - 1)];
}

std::vector<double> ConstraintRows::rows_of_table(std::size_t p, int m, const std::vector<double>& t) {
    const std::size_t p1 = p + 1, pieces = static_cast<std::size_t>(m);
    const std::size_t n = pieces * p + 1;  // the rows of the last span, one more than the others'
    std::vector<double> out(n * p1 * 2);
    for (std::size_t l = 0; l < n; ++l) {
        // Piece j's points i = 0..p-1, the last point of the last piece once.
        const std::size_t j = l / p == pieces ? l / p - 1 : l / p;
        const double* w = &t[(j * p1 + (l - j * p)) * p1];
        for (std::size_t a = 0; a < p1; ++a) out[(l * p1 + a) * 2] = out[(l * p1 + a) * 2 + 1] = w[a];
    }
    return out;
}

void ConstraintRows::bezier_points(std::size_t s, const std::vector<double>& x, std::size_t dim, double* out) const {
    const std::size_t k0 = spans_[s] - p_;
    const double* e = extraction(s);
    for (std::size_t i = 0; i <= p_; ++i)
        for (std::size_t c = 0; c < dim; ++c) {
            double v = 0.0;
            for (std::size_t j = 0; j <= p_; ++j) v += e[i * (p_ + 1) + j] * x[(k0 + j) * dim + c];
            out[i * dim + c] = v;
        }
}

void ConstraintRows::span_rows(std::size_t s, const std::vector<double>& x, std::size_t dim, double* out) const {
    std::array<double, max_p1 * 3> b{};
    bezier_points(s, x, dim, b.data());
    const auto& t = table(pieces_[s]);
    const std::size_t n = offset_[s + 1] - offset_[s];
    for (std::size_t l = 0; l < n; ++l) {
        const std::size_t j = l / p_ == static_cast<std::size_t>(pieces_[s]) ? l / p_ - 1 : l / p_;
        const std::size_t i = l - j * p_;
        const double* w = &t[(j * (p_ + 1) + i) * (p_ + 1)];
        for (std::size_t c = 0; c < dim; ++c) {
            double v = 0.0;
            for (std::size_t a = 0; a <= p_; ++a) v += w[a] * b[a * dim + c];
            out[l * dim + c] = v;
        }
    }
}

void ConstraintRows::apply(const std::vector<double>& x, std::vector<double>& y, std::size_t dim) const {
    y.resize(rows() * dim);
    for (std::size_t s = 0; s < spans_.size(); ++s) span_rows(s, x, dim, &y[offset_[s] * dim]);
}

void ConstraintRows::apply_transpose(const std::vector<double>& y, std::vector<double>& out, std::size_t dim) const {
    out.assign(vars_ * dim, 0.0);
    std::array<double, max_p1 * 3> b{};
    for (std::size_t s = 0; s < spans_.size(); ++s) {
        b.fill(0.0);
        const auto& t = table(pieces_[s]);
        const double* in = &y[offset_[s] * dim];
        const std::size_t n = offset_[s + 1] - offset_[s];
        for (std::size_t l = 0; l < n; ++l) {
            const std::size_t j = l / p_ == static_cast<std::size_t>(pieces_[s]) ? l / p_ - 1 : l / p_;
            const std::size_t i = l - j * p_;
            const double* w = &t[(j * (p_ + 1) + i) * (p_ + 1)];
            for (std::size_t a = 0; a <= p_; ++a)
                for (std::size_t c = 0; c < dim; ++c) b[a * dim + c] += w[a] * in[l * dim + c];
        }
        const std::size_t k0 = spans_[s] - p_;
        const double* e = extraction(s);
        for (std::size_t i = 0; i <= p_; ++i)
            for (std::size_t j = 0; j <= p_; ++j)
                for (std::size_t c = 0; c < dim; ++c) out[(k0 + j) * dim + c] += e[i * (p_ + 1) + j] * b[i * dim + c];
    }
}

void ConstraintRows::row_weights(std::size_t s, std::size_t l, double* w) const {
    const auto& t = table(pieces_[s]);
    const std::size_t j = l / p_ == static_cast<std::size_t>(pieces_[s]) ? l / p_ - 1 : l / p_;
    const std::size_t i = l - j * p_;
    const double* tw = &t[(j * (p_ + 1) + i) * (p_ + 1)];
    const double* e = extraction(s);
    for (std::size_t c = 0; c <= p_; ++c) {
        double v = 0.0;
        for (std::size_t a = 0; a <= p_; ++a) v += tw[a] * e[a * (p_ + 1) + c];
        w[c] = v;
    }
}

void ConstraintRows::add_gram(BandMatrix& m, double rho) const {
    std::array<double, max_p1> w{};
    for (std::size_t s = 0; s < spans_.size(); ++s) {
        const std::size_t k0 = spans_[s] - p_;
        std::array<double, max_p1 * max_p1> g{};
        const std::size_t n = offset_[s + 1] - offset_[s];
        for (std::size_t l = 0; l < n; ++l) {
            row_weights(s, l, w.data());
            for (std::size_t a = 0; a <= p_; ++a)
                for (std::size_t b = 0; b <= a; ++b) g[a * max_p1 + b] += w[a] * w[b];
        }
        for (std::size_t a = 0; a <= p_; ++a)
            for (std::size_t b = 0; b <= a; ++b) m.at(k0 + a, a - b) += rho * g[a * max_p1 + b];
    }
}

}  // namespace tpsmooth::smooth::detail
