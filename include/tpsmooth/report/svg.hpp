#pragma once
// A small SVG plot writer: line plots with axes, ticks, axis labels with
// units, a legend and an optional log scale; bar charts; and a plan view
// (x-y in millimetres, equal aspect) that the HTML report pans and zooms.
// Output is a standalone <svg> element (with xmlns), usable inline in HTML.

#include <cstddef>
#include <string>
#include <vector>

namespace tpsmooth::report {

struct Series {
    std::string name;           // legend text; empty: not in the legend
    std::vector<double> x, y;   // same size
    std::string color = "#1f77b4";
    bool dashed = false;
    double width = 1.5;         // stroke width, px
};

struct Axis {
    std::string label;          // with its unit: "s (mm)"
    bool log = false;           // base-10; values <= 0 are drawn at the lower limit
    // Limits; when min >= max they come from the data (with a margin).
    double min = 0.0, max = 0.0;
};

struct LinePlot {
    std::string id;             // the svg element's id
    std::string title;
    Axis x, y;
    std::vector<Series> series;
    double width = 640, height = 300;  // px
};

// Maps data to pixels inside the plot area [left, left+width] x [top, top+height]
// (y grows downwards on screen: y = max maps to top).
struct Frame {
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data limits
    bool xlog = false, ylog = false;
    double left = 0, top = 0, width = 1, height = 1;  // px
    double px(double x) const;
    double py(double y) const;
};

// "Nice" tick values (1, 2, 5 times a power of ten) covering [lo, hi], about
// `target` of them, all inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// Powers of ten inside [lo, hi] (lo > 0), for a log axis.
std::vector<double> log_ticks(double lo, double hi);
// Short tick label: 0.001, 2.5, 1e-05, 12000.
std::string tick_label(double v);
// XML text escaping of & < > " '.
std::string xml_escape(const std::string& text);

// The indices of at most `max_points` samples of a polyline that keep its
// shape: the first and the last, and in each of max_points/2 buckets of x the
// samples with the smallest and the largest y (min-max decimation keeps
// peaks, such as curvature spikes). All indices when the line is short.
std::vector<std::size_t> decimate(const std::vector<double>& x, const std::vector<double>& y,
                                  std::size_t max_points);

std::string line_plot_svg(const LinePlot& plot);

struct BarGroup {
    std::string label;           // "Case 1, R = 0.025"
    std::vector<double> values;  // one per bar series; NaN: no bar
};
struct BarChart {
    std::string id;
    std::string title;
    std::string y_label;                  // with unit: "improvement (%)"
    std::vector<std::string> series;      // bar names, for the legend
    std::vector<std::string> colors;      // one per series
    std::vector<BarGroup> groups;
    double width = 900, height = 340;
};

std::string bar_chart_svg(const BarChart& chart);

// A path in the plan view (x, y in mm).
struct PlanLine {
    std::string name;
    std::vector<double> x, y;
    std::string color;
    bool dashed = false;
    double width = 1.5;
};
struct PlanView {
    std::string id;
    std::string title;
    std::vector<PlanLine> lines;
    double width = 900, height = 520;  // px; height is the largest when fit_height
    bool fit_height = true;            // shrink the height to the path's aspect ratio
};

// The inner <svg class="plan-data"> has a viewBox in millimetres (y up) and
// non-scaling strokes, so the report's script zooms by changing the viewBox;
// a scale bar (class "scale-bar") is drawn for the initial view.
std::string plan_view_svg(const PlanView& view);

}  // namespace tpsmooth::report
