#include "tpsmooth/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/core.h>

namespace tpsmooth::report {
namespace {

// Layout of a line plot, px: title row, legend row, plot area, tick labels
// and the x label below, tick labels and the rotated y label on the left.
constexpr double margin_left = 78, margin_right = 18, margin_top = 48, margin_bottom = 48;
constexpr const char* font = "font-family=\"Helvetica, Arial, sans-serif\"";

double log10_or_floor(double v, double floor_log) { return v > 0 ? std::log10(v) : floor_log; }

// Data limits of one axis: the given ones, or the data's with a 4 % margin
// (none below zero for non-negative data; decades for log axes).
void axis_limits(const Axis& axis, const std::vector<const std::vector<double>*>& data, double& lo, double& hi) {
    if (axis.min < axis.max) {
        lo = axis.min;
        hi = axis.max;
        return;
    }
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const auto* d : data)
        for (double v : *d) {
            if (!std::isfinite(v) || (axis.log && v <= 0)) continue;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    if (!std::isfinite(lo)) {
        lo = axis.log ? 1e-3 : 0.0;
        hi = 1.0;
    }
    if (axis.log) {
        lo = std::pow(10.0, std::floor(std::log10(lo)));
        hi = std::pow(10.0, std::ceil(std::log10(hi)));
        if (hi <= lo) hi = lo * 10;
        return;
    }
    if (hi <= lo) {
        const double d = lo != 0 ? std::abs(lo) * 0.1 : 1.0;
        lo -= d;
        hi += d;
        return;
    }
    const double m = 0.04 * (hi - lo);
    lo = (lo >= 0 && lo - m < 0) ? 0.0 : lo - m;
    hi += m;
}

std::string dash(bool dashed) { return dashed ? " stroke-dasharray=\"6 4\"" : ""; }

void legend(std::string& out, const std::vector<std::pair<std::string, std::string>>& items,
            const std::vector<bool>& dashed, double x, double y) {
    for (std::size_t i = 0; i < items.size(); ++i) {
        const auto& [name, color] = items[i];
        if (name.empty()) continue;
        const bool d = i < dashed.size() && dashed[i];
        out += fmt::format(
            "<g class=\"legend-item\"><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
            "stroke-width=\"3\"{}/><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" {}>{}</text></g>\n",
            x, y - 4, x + 24, y - 4, color, dash(d), x + 30, y, font, xml_escape(name));
        // Width of the text estimated at 6.6 px per character of 12 px Helvetica.
        x += 30 + 6.6 * static_cast<double>(name.size()) + 22;
    }
}

}  // namespace

double Frame::px(double x) const {
    if (xlog) {
        const double a = std::log10(x0), b = std::log10(x1);
        return left + (log10_or_floor(x, a) - a) / (b - a) * width;
    }
    return left + (x - x0) / (x1 - x0) * width;
}

double Frame::py(double y) const {
    double f;
    if (ylog) {
        const double a = std::log10(y0), b = std::log10(y1);
        f = (log10_or_floor(y, a) - a) / (b - a);
    } else {
        f = (y - y0) / (y1 - y0);
    }
    return top + (1.0 - f) * height;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!(hi > lo) || target < 1) return ticks;
    const double raw = (hi - lo) / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = p;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) {
            step = m * p;
            break;
        }
    // Integer multiples of the step, so 0 is exactly 0.
    const auto k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
    const auto k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
    for (long long k = k0; k <= k1; ++k) ticks.push_back(static_cast<double>(k) * step);
    return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
    std::vector<double> ticks;
    if (!(lo > 0) || !(hi > lo)) return ticks;
    for (int e = static_cast<int>(std::ceil(std::log10(lo) - 1e-9)); e <= static_cast<int>(std::floor(std::log10(hi) + 1e-9)); ++e)
        ticks.push_back(std::pow(10.0, e));
    return ticks;
}

std::string tick_label(double v) {
    if (v == 0.0) return "0";
    return fmt::format("{:.6g}", v);
}

std::string xml_escape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            default: out += c;
        }
    }
    return out;
}

std::vector<std::size_t> decimate(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points) {
    const std::size_t n = std::min(x.size(), y.size());
    std::vector<std::size_t> idx;
    if (n <= max_points || max_points < 4) {
        idx.resize(n);
        for (std::size_t i = 0; i < n; ++i) idx[i] = i;
        return idx;
    }
    const std::size_t buckets = (max_points - 2) / 2;
    const double x0 = x.front(), x1 = x.back();
    idx.push_back(0);
    std::size_t i = 1;
    for (std::size_t b = 0; b < buckets && i < n - 1; ++b) {
        // Buckets by position in the index when x is not increasing.
        const double edge = x1 > x0 ? x0 + (x1 - x0) * static_cast<double>(b + 1) / static_cast<double>(buckets)
                                    : 0.0;
        const std::size_t end_by_index = 1 + (n - 2) * (b + 1) / buckets;
        std::size_t lo = i, hi = i, j = i;
        for (; j < n - 1 && (x1 > x0 ? (x[j] <= edge || b + 1 == buckets) : j < end_by_index); ++j) {
            if (y[j] < y[lo]) lo = j;
            if (y[j] > y[hi]) hi = j;
        }
        if (j == i) continue;  // empty bucket
        idx.push_back(std::min(lo, hi));
        if (hi != lo) idx.push_back(std::max(lo, hi));
        i = j;
    }
    idx.push_back(n - 1);
    return idx;
}

std::string line_plot_svg(const LinePlot& plot) {
    std::vector<const std::vector<double>*> xs, ys;
    for (const Series& s : plot.series) {
        xs.push_back(&s.x);
        ys.push_back(&s.y);
    }
    Frame f;
    f.xlog = plot.x.log;
    f.ylog = plot.y.log;
    axis_limits(plot.x, xs, f.x0, f.x1);
    axis_limits(plot.y, ys, f.y0, f.y1);
    f.left = margin_left;
    f.top = margin_top;
    f.width = plot.width - margin_left - margin_right;
    f.height = plot.height - margin_top - margin_bottom;

    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"plot\" width=\"{:.0f}\" height=\"{:.0f}\" "
        "viewBox=\"0 0 {:.0f} {:.0f}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        xml_escape(plot.id), plot.width, plot.height, plot.width, plot.height);
    out += fmt::format("<text x=\"{:.1f}\" y=\"18\" font-size=\"14\" font-weight=\"bold\" {}>{}</text>\n", f.left, font,
                       xml_escape(plot.title));
    const std::string clip = plot.id + "-clip";
    out += fmt::format("<defs><clipPath id=\"{}\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>"
                       "</clipPath></defs>\n",
                       xml_escape(clip), f.left, f.top, f.width, f.height);

    // Grid and ticks.
    const auto xt = f.xlog ? log_ticks(f.x0, f.x1) : nice_ticks(f.x0, f.x1, 8);
    const auto yt = f.ylog ? log_ticks(f.y0, f.y1) : nice_ticks(f.y0, f.y1, 5);
    out += "<g class=\"x-ticks\">\n";
    for (double v : xt) {
        const double p = f.px(v);
        out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#e4e4e4\"/>"
                           "<text x=\"{0:.1f}\" y=\"{3:.1f}\" font-size=\"11\" text-anchor=\"middle\" {4}>{5}</text>\n",
                           p, f.top, f.top + f.height, f.top + f.height + 15, font, tick_label(v));
    }
    out += "</g>\n<g class=\"y-ticks\">\n";
    for (double v : yt) {
        const double p = f.py(v);
        out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#e4e4e4\"/>"
                           "<text x=\"{3:.1f}\" y=\"{4:.1f}\" font-size=\"11\" text-anchor=\"end\" {5}>{6}</text>\n",
                           f.left, p, f.left + f.width, f.left - 5, p + 4, font, tick_label(v));
    }
    out += "</g>\n";
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
                       "stroke=\"#444\"/>\n",
                       f.left, f.top, f.width, f.height);
    out += fmt::format("<text class=\"x-label\" x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\" "
                       "{}>{}</text>\n",
                       f.left + f.width / 2, plot.height - 8, font, xml_escape(plot.x.label));
    out += fmt::format("<text class=\"y-label\" transform=\"translate(16 {:.1f}) rotate(-90)\" font-size=\"12\" "
                       "text-anchor=\"middle\" {}>{}</text>\n",
                       f.top + f.height / 2, font, xml_escape(plot.y.label));

    // Data, clipped to the plot area.
    out += fmt::format("<g clip-path=\"url(#{})\">\n", xml_escape(clip));
    for (const Series& s : plot.series) {
        out += fmt::format("<polyline class=\"series\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{} "
                           "stroke-linejoin=\"round\" points=\"",
                           s.color, s.width, dash(s.dashed));
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
            out += fmt::format("{:.1f},{:.1f} ", f.px(s.x[i]), f.py(s.y[i]));
        }
        out += "\"/>\n";
    }
    out += "</g>\n";

    std::vector<std::pair<std::string, std::string>> items;
    std::vector<bool> dashed;
    for (const Series& s : plot.series) {
        items.emplace_back(s.name, s.color);
        dashed.push_back(s.dashed);
    }
    legend(out, items, dashed, f.left, 38);
    out += "</svg>\n";
    return out;
}

std::string bar_chart_svg(const BarChart& chart) {
    constexpr double bottom = 100;  // room for the rotated group labels
    Frame f;
    f.left = margin_left;
    f.top = margin_top;
    f.width = chart.width - margin_left - margin_right;
    f.height = chart.height - margin_top - bottom;
    double lo = 0, hi = 0;
    for (const BarGroup& g : chart.groups)
        for (double v : g.values)
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    if (hi <= lo) hi = lo + 1;
    const double m = 0.05 * (hi - lo);
    f.y0 = lo < 0 ? lo - m : 0.0;
    f.y1 = hi + m;
    f.x0 = 0;
    f.x1 = std::max<double>(1.0, static_cast<double>(chart.groups.size()));

    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"plot bar-chart\" width=\"{:.0f}\" "
        "height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        xml_escape(chart.id), chart.width, chart.height, chart.width, chart.height);
    out += fmt::format("<text x=\"{:.1f}\" y=\"18\" font-size=\"14\" font-weight=\"bold\" {}>{}</text>\n", f.left, font,
                       xml_escape(chart.title));
    for (double v : nice_ticks(f.y0, f.y1, 6)) {
        const double p = f.py(v);
        out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"{3}\"/>"
                           "<text x=\"{4:.1f}\" y=\"{5:.1f}\" font-size=\"11\" text-anchor=\"end\" {6}>{7}</text>\n",
                           f.left, p, f.left + f.width, v == 0 ? "#444" : "#e4e4e4", f.left - 5, p + 4, font,
                           tick_label(v));
    }
    out += fmt::format("<text class=\"y-label\" transform=\"translate(16 {:.1f}) rotate(-90)\" font-size=\"12\" "
                       "text-anchor=\"middle\" {}>{}</text>\n",
                       f.top + f.height / 2, font, xml_escape(chart.y_label));
    const std::size_t ns = std::max<std::size_t>(1, chart.series.size());
    const double gw = f.width / f.x1;
    const double bw = 0.8 * gw / static_cast<double>(ns);
    for (std::size_t g = 0; g < chart.groups.size(); ++g) {
        const BarGroup& group = chart.groups[g];
        const double gx = f.left + gw * static_cast<double>(g);
        for (std::size_t k = 0; k < group.values.size() && k < ns; ++k) {
            const double v = group.values[k];
            if (!std::isfinite(v)) continue;
            const double y0 = f.py(0), y1 = f.py(v);
            const std::string color = k < chart.colors.size() ? chart.colors[k] : "#888";
            out += fmt::format("<rect class=\"bar\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                               "fill=\"{}\"><title>{}: {:.2f}</title></rect>\n",
                               gx + 0.1 * gw + bw * static_cast<double>(k), std::min(y0, y1), bw, std::abs(y1 - y0),
                               color, xml_escape(k < chart.series.size() ? chart.series[k] : ""), v);
        }
        out += fmt::format("<text x=\"{0:.1f}\" y=\"{1:.1f}\" font-size=\"11\" text-anchor=\"end\" "
                           "transform=\"rotate(-35 {0:.1f} {1:.1f})\" {2}>{3}</text>\n",
                           gx + gw / 2, f.top + f.height + 14, font, xml_escape(group.label));
    }
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
                       "stroke=\"#444\"/>\n",
                       f.left, f.top, f.width, f.height);
    std::vector<std::pair<std::string, std::string>> items;
    for (std::size_t k = 0; k < chart.series.size(); ++k)
        items.emplace_back(chart.series[k], k < chart.colors.size() ? chart.colors[k] : "#888");
    legend(out, items, {}, f.left, 38);
    out += "</svg>\n";
    return out;
}

std::string plan_view_svg(const PlanView& view) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const PlanLine& l : view.lines)
        for (std::size_t i = 0; i < std::min(l.x.size(), l.y.size()); ++i) {
            x0 = std::min(x0, l.x[i]);
            x1 = std::max(x1, l.x[i]);
            y0 = std::min(y0, l.y[i]);
            y1 = std::max(y1, l.y[i]);
        }
    if (!std::isfinite(x0)) x0 = y0 = 0, x1 = y1 = 1;
    const double span = std::max({x1 - x0, y1 - y0, 1e-6});
    const double m = 0.04 * span;
    const double vx = x0 - m, vy = -y1 - m, vw = std::max(x1 - x0, 1e-6 * span) + 2 * m,
                 vh = std::max(y1 - y0, 1e-6 * span) + 2 * m;
    // The height follows the path's aspect ratio (within limits), so a long
    // flat part does not leave most of the view empty.
    const double ix = 10, iy = 28, iw = view.width - 20;
    const double height = view.fit_height ? std::clamp(iw * vh / vw + 64, 240.0, view.height) : view.height;
    const double ih = height - 64;

    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"plot plan-view\" width=\"{:.0f}\" "
        "height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        xml_escape(view.id), view.width, height, view.width, height);
    out += fmt::format("<text x=\"{:.1f}\" y=\"18\" font-size=\"14\" font-weight=\"bold\" {}>{}</text>\n", ix, font,
                       xml_escape(view.title));
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fcfcfc\" "
                       "stroke=\"#444\"/>\n",
                       ix, iy, iw, ih);
    // Millimetres, y up: points are written as (x, -y).
    out += fmt::format("<svg class=\"plan-data\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                       "viewBox=\"{:.6g} {:.6g} {:.6g} {:.6g}\" preserveAspectRatio=\"xMidYMid meet\" "
                       "data-home=\"{:.6g} {:.6g} {:.6g} {:.6g}\">\n",
                       ix, iy, iw, ih, vx, vy, vw, vh, vx, vy, vw, vh);
    for (const PlanLine& l : view.lines) {
        out += fmt::format("<polyline class=\"plan-line\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{} "
                           "vector-effect=\"non-scaling-stroke\" stroke-linejoin=\"round\" points=\"",
                           l.color, l.width, dash(l.dashed));
        for (std::size_t i = 0; i < std::min(l.x.size(), l.y.size()); ++i)
            out += fmt::format("{:.4f},{:.4f} ", l.x[i], 0.0 - l.y[i]);
        out += "\"/>\n";
    }
    out += "</svg>\n";
    const double scale = std::min(iw / vw, ih / vh);  // px per mm ("meet")
    // Scale bar: the largest 1, 2 or 5 times a power of ten up to an eighth
    // of the view (the report's script does the same on zoom).
    const double eighth = vw / 8, p10 = std::pow(10.0, std::floor(std::log10(eighth)));
    const double len = (eighth / p10 >= 5 ? 5 : eighth / p10 >= 2 ? 2 : 1) * p10;
    const double by = height - 14;
    const double bx = ix + iw - iw / 8 - 90;  // room for the longest bar and its text
    out += fmt::format("<g class=\"scale-bar\"><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
                       "stroke=\"#000\" stroke-width=\"2\"/><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" "
                       "y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"2\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
                       "font-size=\"12\" {}>{} mm</text></g>\n",
                       bx, by, bx + len * scale, by, bx, by - 5, bx, by + 5, bx + len * scale + 8, by + 4, font,
                       tick_label(len));
    std::vector<std::pair<std::string, std::string>> items;
    std::vector<bool> dashed;
    for (const PlanLine& l : view.lines) {
        items.emplace_back(l.name, l.color);
        dashed.push_back(l.dashed);
    }
    legend(out, items, dashed, ix, by + 4);
    out += "</svg>\n";
    return out;
}

}  // namespace tpsmooth::report
