#include "tpsmooth/report/html.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <set>
#include <system_error>

#include <fmt/core.h>

#include "tpsmooth/band/tolerance_band.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/report/svg.hpp"

namespace tpsmooth::report {
namespace {

const char* const before_color = "#d62728";
const char* const after_color = "#1f77b4";
const char* const before_vlim_color = "#f0a0a0";
const char* const after_vlim_color = "#90c0e8";
const char* const band_color = "#2ca02c";

// The figures of the summary table for one path.
struct Figures {
    double length = 0, curvature_avg = 0, curvature_max = 0, time = 0, feedrate_avg = 0, vlim_min = 0;
};

// A path sampled along its arc length.
struct Samples {
    std::vector<double> t, s, x, y, kappa;
};

Samples sample_path(const BSpline& p, std::size_t target) {
    Samples out;
    const ArcLengthMap map(p);
    const auto breaks = p.breakpoints();
    const std::size_t spans = std::max<std::size_t>(1, breaks.size() - 1);
    const std::size_t per_span = std::clamp<std::size_t>(target / spans, 4, 200);
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
        for (std::size_t j = 0; j < per_span; ++j)
            out.t.push_back(breaks[k] + (breaks[k + 1] - breaks[k]) * static_cast<double>(j) /
                                            static_cast<double>(per_span));
    out.t.push_back(p.t_max());
    for (double t : out.t) {
        const Vec3 q = p.eval(t);
        out.s.push_back(map.s_at(t));
        out.x.push_back(q.x());
        out.y.push_back(q.y());
        out.kappa.push_back(curvature(p, t));
    }
    return out;
}

template <class F>
void pick(const std::vector<std::size_t>& idx, const std::vector<double>& in, std::vector<double>& out, F f) {
    out.clear();
    for (std::size_t i : idx) out.push_back(f(in[i]));
}

Series series(std::string name, const std::vector<double>& x, const std::vector<double>& y, const char* color,
              std::size_t max_points, bool dashed = false) {
    Series s;
    s.name = std::move(name);
    s.color = color;
    s.dashed = dashed;
    const auto idx = decimate(x, y, max_points);
    for (std::size_t i : idx) {
        s.x.push_back(x[i]);
        s.y.push_back(y[i]);
    }
    return s;
}

PlanLine plan_line(std::string name, const std::vector<double>& x, const std::vector<double>& y, const char* color,
                   std::size_t max_points, double width = 1.5, bool dashed = false) {
    PlanLine l;
    l.name = std::move(name);
    l.color = color;
    l.width = width;
    l.dashed = dashed;
    // Uniform thinning in the index keeps the plan view's samples evenly
    // spread over the path (they are uniform per knot span).
    const std::size_t n = x.size();
    const std::size_t step = n > max_points ? (n + max_points - 1) / max_points : 1;
    for (std::size_t i = 0; i < n; i += step) {
        l.x.push_back(x[i]);
        l.y.push_back(y[i]);
    }
    if (n > 0 && (n - 1) % step != 0) {
        l.x.push_back(x.back());
        l.y.push_back(y.back());
    }
    return l;
}

struct PathAnalysis {
    Figures figures;
    Samples samples;
    feed::PlanResult plan;
};

PathAnalysis analyze_path(const BSpline& p, const ReportData& data, std::size_t target) {
    PathAnalysis a;
    a.samples = sample_path(p, target);
    const CurvatureStats k = curvature_stats(p, data.precision);
    a.plan = feed::plan(p, data.limits, data.plan);
    a.figures.length = arc_length(p);
    a.figures.curvature_avg = k.average;
    a.figures.curvature_max = k.maximum;
    a.figures.time = a.plan.time;
    a.figures.feedrate_avg = a.plan.time > 0 ? a.figures.length / a.plan.time : 0.0;
    a.figures.vlim_min = a.plan.vlim_min;
    return a;
}

Figures figures_of(const analysis::PathMetrics& m) {
    return {m.length, m.curvature_avg, m.curvature_max, m.time, m.feedrate_avg, m.vlim_min};
}

struct PassPlots {
    std::string name;
    Figures before;
    std::optional<Figures> after;
    double deviation_max = 0;  // max |Q - P| over the report's samples
    std::vector<std::pair<std::string, std::string>> svgs;  // id, svg; kappa log versions end in "-log"
};

PassPlots pass_plots(const PassData& pass, std::size_t number, const ReportData& data, std::size_t max_points) {
    PassPlots out;
    out.name = pass.name.empty() ? fmt::format("pass {}", number) : pass.name;
    const std::size_t target = 3 * max_points;
    const PathAnalysis b = analyze_path(pass.original, data, target);
    std::optional<PathAnalysis> a;
    if (pass.smoothed) a = analyze_path(*pass.smoothed, data, target);
    out.before = pass.before ? figures_of(*pass.before) : b.figures;
    if (a) out.after = pass.after ? figures_of(*pass.after) : a->figures;
    const std::string n = std::to_string(number);

    // Plan view: original, band (eq. 3.2), smoothed.
    PlanView view;
    view.id = "plan-" + n;
    view.title = fmt::format("Plan view, {}", out.name);
    view.width = 1290;  // two plots and their gap: a row of its own
    view.height = 640;
    view.lines.push_back(plan_line("original", b.samples.x, b.samples.y, "#000000", 2 * max_points, 1.2));
    if (pass.smoothed && pass.tolerance > 0) {
        std::vector<double> px, py, mx, my;
        try {
            for (double t : b.samples.t) {
                const BandPoints bp = band_points(pass.original, t, pass.tolerance);
                px.push_back(bp.plus.x());
                py.push_back(bp.plus.y());
                mx.push_back(bp.minus.x());
                my.push_back(bp.minus.y());
            }
            view.lines.push_back(plan_line(fmt::format("band ±R = {} mm", pass.tolerance), px, py, band_color,
                                           2 * max_points, 1.0));
            view.lines.push_back(plan_line("", mx, my, band_color, 2 * max_points, 1.0));
        } catch (const Unsupported&) {
            // A non-planar 3-D pass has no band normal (eq. 3.2): its plan view shows the paths only.
        }
    }
    if (a) view.lines.push_back(plan_line("smoothed", a->samples.x, a->samples.y, after_color, 2 * max_points, 1.6));
    out.svgs.emplace_back(view.id, plan_view_svg(view));

    // Curvature along s, linear and log.
    LinePlot k;
    k.id = "kappa-" + n;
    k.title = fmt::format("Curvature κ(s), {}", out.name);
    k.x.label = "arc length s (mm)";
    k.y.label = "curvature κ (1/mm)";
    k.series.push_back(series(a ? "before" : "κ", b.samples.s, b.samples.kappa, before_color, max_points));
    if (a) k.series.push_back(series("after", a->samples.s, a->samples.kappa, after_color, max_points));
    out.svgs.emplace_back(k.id, line_plot_svg(k));
    // Straight pieces have κ = 0: on the log axis they sit at the lower
    // limit, six decades below the largest curvature.
    double kmax = 0;
    for (const Series& s : k.series)
        for (double v : s.y) kmax = std::max(kmax, v);
    k.id += "-log";
    k.y.log = true;
    k.y.label = "curvature κ (1/mm, log scale)";
    if (kmax > 0) {
        k.y.max = std::pow(10.0, std::ceil(std::log10(kmax)));
        double kmin = k.y.max;
        for (const Series& s : k.series)
            for (double v : s.y)
                if (v > 0) kmin = std::min(kmin, v);
        k.y.min = std::max(std::pow(10.0, std::floor(std::log10(kmin))), k.y.max * 1e-6);
        if (k.y.min >= k.y.max) k.y.min = k.y.max / 10;
    }
    out.svgs.emplace_back(k.id, line_plot_svg(k));

    // Feedrate along s with the velocity limit curve.
    auto speed_series = [&](const PathAnalysis& p, std::string name, const char* color) {
        std::vector<double> v;
        for (double s : p.plan.vlim.s) v.push_back(p.plan.plan.speed_at(s));
        return series(std::move(name), p.plan.vlim.s, v, color, max_points);
    };
    LinePlot f;
    f.id = "feed-" + n;
    f.title = fmt::format("Feedrate v(s) and velocity limit vlim(s), {}", out.name);
    f.x.label = "arc length s (mm)";
    f.y.label = "feedrate (mm/s)";
    f.y.min = 0;
    f.y.max = data.limits.feed * 1.08;
    f.series.push_back(series(a ? "vlim before" : "vlim", b.plan.vlim.s, b.plan.vlim.vlim, before_vlim_color,
                              max_points, true));
    if (a) f.series.push_back(series("vlim after", a->plan.vlim.s, a->plan.vlim.vlim, after_vlim_color, max_points, true));
    f.series.push_back(speed_series(b, a ? "v before" : "v", before_color));
    if (a) f.series.push_back(speed_series(*a, "v after", after_color));
    out.svgs.emplace_back(f.id, line_plot_svg(f));

    // The S-curve profile in time.
    auto time_series = [&](const PathAnalysis& p, std::string name, const char* color) {
        std::vector<double> t, v;
        const double dt = p.plan.plan.time() > 0 ? p.plan.plan.time() / static_cast<double>(3 * max_points) : 1.0;
        for (const feed::ProfileSample& q : p.plan.plan.sample(dt)) {
            t.push_back(q.t);
            v.push_back(q.state.v);
        }
        return series(std::move(name), t, v, color, max_points);
    };
    LinePlot sc;
    sc.id = "scurve-" + n;
    sc.title = fmt::format("S-curve feed profile v(t), {}", out.name);
    sc.x.label = "time t (s)";
    sc.y.label = "feedrate (mm/s)";
    sc.y.min = 0;
    sc.y.max = data.limits.feed * 1.08;
    sc.series.push_back(time_series(b, a ? "before" : "v", before_color));
    if (a) sc.series.push_back(time_series(*a, "after", after_color));
    out.svgs.emplace_back(sc.id, line_plot_svg(sc));

    // Deviation |Q(t) - P(t)| at the same parameter (both methods keep the
    // parameter range), along the original's arc length.
    if (a) {
        const BSpline& q = *pass.smoothed;
        const BSpline& p = pass.original;
        std::vector<double> dev;
        for (double t : b.samples.t) {
            const double u = q.t_min() + (t - p.t_min()) / (p.t_max() - p.t_min()) * (q.t_max() - q.t_min());
            dev.push_back((q.eval(u) - p.eval(t)).norm());
            out.deviation_max = std::max(out.deviation_max, dev.back());
        }
        LinePlot d;
        d.id = "deviation-" + n;
        d.title = fmt::format("Deviation |Q(t) − P(t)| along the original path, {}", out.name);
        d.x.label = "arc length s of the original (mm)";
        d.y.label = "deviation (mm)";
        d.y.min = 0;
        d.y.max = 1.12 * std::max({pass.tolerance, pass.deviation_certified, out.deviation_max, 1e-12});
        d.series.push_back(series("|Q − P|", b.samples.s, dev, after_color, max_points));
        const std::vector<double> ends{b.samples.s.front(), b.samples.s.back()};
        d.series.push_back(series(fmt::format("tolerance R = {} mm", pass.tolerance), ends,
                                  {pass.tolerance, pass.tolerance}, before_color, 2, true));
        d.series.push_back(series(fmt::format("certified bound {:.4g} mm", pass.deviation_certified), ends,
                                  {pass.deviation_certified, pass.deviation_certified}, "#000000", 2, true));
        out.svgs.emplace_back(d.id, line_plot_svg(d));
    }
    return out;
}

std::string pct(double before, double after) {
    if (before == 0.0) return "–";
    return fmt::format("{:+.2f} %", 100.0 * (after - before) / before);
}

std::string summary_table(const PassData& pass, const PassPlots& p) {
    std::string out = "<table class=\"summary\">\n<tr><th></th><th>";
    out += p.after ? "before</th><th>after</th><th>change</th></tr>\n" : "value</th></tr>\n";
    auto row = [&](const char* name, const char* unit, double Figures::*m, const char* spec) {
        out += fmt::format("<tr><td>{} ({})</td><td>{}</td>", name, unit, fmt::format(fmt::runtime(spec), p.before.*m));
        if (p.after)
            out += fmt::format("<td>{}</td><td>{}</td>", fmt::format(fmt::runtime(spec), (*p.after).*m),
                               pct(p.before.*m, (*p.after).*m));
        out += "</tr>\n";
    };
    row("length", "mm", &Figures::length, "{:.4f}");
    row("curvature avg", "1/mm", &Figures::curvature_avg, "{:.6g}");
    row("curvature max", "1/mm", &Figures::curvature_max, "{:.6g}");
    row("machining time", "s", &Figures::time, "{:.4f}");
    row("feedrate avg", "mm/s", &Figures::feedrate_avg, "{:.2f}");
    row("vlim min", "mm/s", &Figures::vlim_min, "{:.4g}");
    if (p.after) {
        out += fmt::format("<tr><td>deviation (mm)</td><td colspan=\"3\">certified ≤ {:.6g}, sampled {:.6g} "
                           "(report samples {:.6g}); tolerance R = {}</td></tr>\n",
                           pass.deviation_certified, pass.deviation_sampled, p.deviation_max, pass.tolerance);
        out += fmt::format("<tr><td>CPU time (s)</td><td colspan=\"3\">{:.3f} ({} iterations)</td></tr>\n",
                           pass.cpu_seconds, pass.iterations);
        if (!pass.note.empty())
            out += fmt::format("<tr><td>note</td><td colspan=\"3\">{}</td></tr>\n", xml_escape(pass.note));
    }
    out += "</table>\n";
    return out;
}

std::size_t points_per_plot(std::size_t passes) {
    // About 2000 points a plot for one pass; fewer for long programs so that
    // the page stays a few megabytes.
    return std::clamp<std::size_t>(20000 / std::max<std::size_t>(1, passes), 300, 2000);
}

std::vector<std::string> bench_methods(const ReportData& data) {
    std::vector<std::string> methods;
    for (const BenchRow& r : data.bench)
        if (r.tolerance > 0 && std::find(methods.begin(), methods.end(), r.method) == methods.end())
            methods.push_back(r.method);
    return methods;
}

std::vector<std::pair<std::string, std::string>> bench_charts(const ReportData& data) {
    const auto methods = bench_methods(data);
    std::vector<std::string> cases;
    std::vector<double> tolerances;
    for (const BenchRow& r : data.bench) {
        if (std::find(cases.begin(), cases.end(), r.case_title) == cases.end()) cases.push_back(r.case_title);
        if (r.tolerance > 0 && std::find(tolerances.begin(), tolerances.end(), r.tolerance) == tolerances.end())
            tolerances.push_back(r.tolerance);
    }
    const char* palette[] = {"#7f7f7f", "#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
    auto chart = [&](bool feedrate) {
        BarChart c;
        c.id = feedrate ? "bench-feedrate" : "bench-curvature";
        c.title = feedrate ? "Average feedrate improvement per case and tolerance (Table 2)"
                           : "Average curvature improvement per case and tolerance (Table 1)";
        c.y_label = "improvement (%)";
        c.width = 1290;
        c.series.push_back("paper, published");
        c.colors.push_back(palette[0]);
        for (std::size_t m = 0; m < methods.size(); ++m) {
            c.series.push_back(methods[m] + " method, tpsmooth");
            c.colors.push_back(palette[(m + 1) % 5]);
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (const std::string& name : cases)
            for (double R : tolerances) {
                BarGroup g;
                // "Test Case 3: Pocket" -> "Case 3, R = 0.025"
                std::string shortname = name;
                if (shortname.rfind("Test ", 0) == 0) shortname = shortname.substr(5);
                if (auto colon = shortname.find(':'); colon != std::string::npos) shortname.resize(colon);
                g.label = fmt::format("{}, R = {}", shortname, R);
                g.values.assign(methods.size() + 1, nan);
                for (const BenchRow& r : data.bench) {
                    if (r.case_title != name || r.tolerance != R) continue;
                    const auto paper = feedrate ? r.paper_feedrate_pct : r.paper_curvature_pct;
                    if (paper) g.values[0] = *paper;
                    const auto it = std::find(methods.begin(), methods.end(), r.method);
                    g.values[1 + static_cast<std::size_t>(it - methods.begin())] =
                        feedrate ? r.feedrate_pct : r.curvature_pct;
                }
                c.groups.push_back(g);
            }
        return std::make_pair(c.id, bar_chart_svg(c));
    };
    return {chart(false), chart(true)};
}

std::string opt(const std::optional<double>& v, const char* spec) {
    return v ? fmt::format(fmt::runtime(spec), *v) : "–";
}

std::string bench_tables(const ReportData& data) {
    std::string out = "<h2>Table 1: curvature</h2>\n<table class=\"bench\" id=\"table-1\">\n<tr><th>case</th>"
                      "<th>method</th><th>path tol (mm)</th><th>curv avg (1/mm)</th><th>% impr</th>"
                      "<th>paper curv avg</th><th>paper % impr</th><th>certified dev (mm)</th><th>CPU (s)</th></tr>\n";
    const std::string first = data.bench.empty() ? "" : data.bench.front().method;
    for (const BenchRow& r : data.bench) {
        const bool orig = r.tolerance == 0;
        if (orig && r.method != first) continue;  // one Original row per case
        out += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{:.6f}</td><td>{:.2f}</td><td>{}</td>"
                           "<td>{}</td><td>{}</td><td>{}</td></tr>\n",
                           orig ? " class=\"original\"" : "", xml_escape(r.case_title), orig ? "" : r.method,
                           orig ? "Original" : fmt::format("{}", r.tolerance), r.curvature_avg, r.curvature_pct,
                           opt(r.paper_curvature_avg, "{:.6f}"), opt(r.paper_curvature_pct, "{:.2f}"),
                           orig ? "–" : fmt::format("{:.6f}", r.deviation_certified),
                           orig ? "–" : fmt::format("{:.3f}", r.cpu_seconds));
    }
    out += "</table>\n<h2>Table 2: feedrate and machining time</h2>\n<table class=\"bench\" id=\"table-2\">\n"
           "<tr><th>case</th><th>method</th><th>path tol (mm)</th><th>feedrate avg (mm/s)</th><th>% impr</th>"
           "<th>paper feedrate</th><th>paper % impr</th><th>time (s)</th><th>% saved</th></tr>\n";
    for (const BenchRow& r : data.bench) {
        const bool orig = r.tolerance == 0;
        if (orig && r.method != first) continue;
        out += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{:.1f}</td><td>{:.2f}</td><td>{}</td>"
                           "<td>{}</td><td>{:.4f}</td><td>{:.2f}</td></tr>\n",
                           orig ? " class=\"original\"" : "", xml_escape(r.case_title), orig ? "" : r.method,
                           orig ? "Original" : fmt::format("{}", r.tolerance), r.feedrate_avg, r.feedrate_pct,
                           opt(r.paper_feedrate_avg, "{:.1f}"), opt(r.paper_feedrate_pct, "{:.2f}"), r.time,
                           r.time_saved_pct);
    }
    out += "</table>\n";
    return out;
}

const char* const style = R"(
body { font-family: Helvetica, Arial, sans-serif; margin: 16px 24px; color: #222; background: #f6f6f6; }
h1 { font-size: 20px; margin: 0 0 4px 0; } h2 { font-size: 16px; margin: 18px 0 6px 0; }
.meta { color: #555; font-size: 13px; margin-bottom: 10px; }
table { border-collapse: collapse; background: white; font-size: 13px; margin: 4px 0 10px 0; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
tr.original td { background: #f0f0f0; }
#pass-list tr[data-pass] { cursor: pointer; } #pass-list tr.selected td { background: #dbe9f7; }
.plots { display: flex; flex-wrap: wrap; gap: 10px; align-items: flex-start; }
.plots svg { background: white; border: 1px solid #ddd; }
.plan-view { cursor: grab; }
.pass { display: none; } .pass.shown { display: block; }
.hint { color: #555; font-size: 12px; }
.kappa-log { display: none; } body.log .kappa-log { display: inline; } body.log .kappa-lin { display: none; }
)";

const char* const script = R"(
(function () {
  function nice(x) {
    var p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
  }
  function setView(inner, v) {
    inner.setAttribute('viewBox', v.join(' '));
    var outer = inner.ownerSVGElement, bar = outer.querySelector('.scale-bar');
    if (!bar) return;
    var iw = +inner.getAttribute('width'), ih = +inner.getAttribute('height');
    var scale = Math.min(iw / v[2], ih / v[3]), len = nice(v[2] / 8);
    var line = bar.querySelector('line'), text = bar.querySelector('text');
    var x1 = +line.getAttribute('x1');
    line.setAttribute('x2', x1 + len * scale);
    text.setAttribute('x', x1 + len * scale + 8);
    text.textContent = (+len.toPrecision(6)) + ' mm';
  }
  document.querySelectorAll('svg.plan-data').forEach(function (inner) {
    var outer = inner.ownerSVGElement, drag = null;
    function view() { return inner.getAttribute('viewBox').split(/\s+/).map(Number); }
    function toUser(e) {
      var p = inner.createSVGPoint(); p.x = e.clientX; p.y = e.clientY;
      return p.matrixTransform(inner.getScreenCTM().inverse());
    }
    outer.addEventListener('wheel', function (e) {
      e.preventDefault();
      var v = view(), u = toUser(e), f = Math.exp(e.deltaY * 0.0015);
      setView(inner, [u.x - (u.x - v[0]) * f, u.y - (u.y - v[1]) * f, v[2] * f, v[3] * f]);
    }, { passive: false });
    outer.addEventListener('mousedown', function (e) {
      drag = { x: e.clientX, y: e.clientY, v: view(), k: inner.getScreenCTM().a };
      outer.style.cursor = 'grabbing';
    });
    window.addEventListener('mousemove', function (e) {
      if (!drag) return;
      setView(inner, [drag.v[0] - (e.clientX - drag.x) / drag.k, drag.v[1] - (e.clientY - drag.y) / drag.k,
                      drag.v[2], drag.v[3]]);
    });
    window.addEventListener('mouseup', function () { drag = null; outer.style.cursor = ''; });
    outer.addEventListener('dblclick', function () {
      setView(inner, inner.getAttribute('data-home').split(/\s+/).map(Number));
    });
  });
  var rows = document.querySelectorAll('#pass-list tr[data-pass]');
  function show(n) {
    document.querySelectorAll('.pass').forEach(function (s) { s.classList.toggle('shown', s.id === 'pass-' + n); });
    rows.forEach(function (r) { r.classList.toggle('selected', r.getAttribute('data-pass') === String(n)); });
  }
  rows.forEach(function (r) { r.addEventListener('click', function () { show(r.getAttribute('data-pass')); }); });
  if (rows.length) show(rows[0].getAttribute('data-pass'));
  else { var first = document.querySelector('.pass'); if (first) first.classList.add('shown'); }
  var log = document.getElementById('log-scale');
  if (log) log.addEventListener('change', function () { document.body.classList.toggle('log', log.checked); });
  document.body.setAttribute('data-ready', '1');
})();
)";

struct Report {
    std::vector<PassPlots> passes;
    std::vector<std::size_t> numbers;  // program pass number of each of `passes`
    std::vector<std::pair<std::string, std::string>> bench;
};

Report build(const ReportData& data) {
    Report r;
    const std::size_t max_points = points_per_plot(data.passes.size());
    for (std::size_t i = 0; i < data.passes.size(); ++i) {
        const std::size_t number = data.passes[i].number ? data.passes[i].number : i + 1;
        r.passes.push_back(pass_plots(data.passes[i], number, data, max_points));
        r.numbers.push_back(number);
    }
    if (!data.bench.empty()) r.bench = bench_charts(data);
    return r;
}

}  // namespace

PassCollector::PassCollector(ReportData& data, std::size_t max_plotted)
    : data_(data), max_plotted_(std::max<std::size_t>(max_plotted, 1)) {}

void PassCollector::add(PassData pass, PassRow row) {
    pass.number = row.number;
    data_.passes.push_back(std::move(pass));
    rows_.push_back(std::move(row));
    if (data_.passes.size() <= max_plotted_) return;
    // Drop the plot of the least interesting pass (the later one among equals).
    auto key = [](const PassRow& r) { return r.time_after ? r.time_before - *r.time_after : r.time_before; };
    std::size_t drop = 0;
    for (std::size_t i = 1; i < rows_.size(); ++i)
        if (key(rows_[i]) <= key(rows_[drop])) drop = i;
    data_.unplotted.push_back(std::move(rows_[drop]));
    rows_.erase(rows_.begin() + static_cast<std::ptrdiff_t>(drop));
    data_.passes.erase(data_.passes.begin() + static_cast<std::ptrdiff_t>(drop));
}

std::string html(const ReportData& data) {
    const Report r = build(data);
    std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    out += fmt::format("<title>tpsmooth {}: {}</title>\n<style>{}</style>\n</head>\n<body>\n", xml_escape(data.command),
                       xml_escape(data.title), style);
    out += fmt::format("<h1>tpsmooth {}: {}</h1>\n", xml_escape(data.command), xml_escape(data.title));
    out += fmt::format("<div class=\"meta\">{}feed limits F = {} mm/s, A = {} mm/s², J = {} mm/s³; curvature "
                       "average over {} samples per knot span.</div>\n",
                       data.method.empty() ? "" : fmt::format("Method: {}; ", xml_escape(data.method)),
                       data.limits.feed, data.limits.accel, data.limits.jerk, data.precision);

    if (!r.passes.empty()) {
        const bool smoothed = r.passes.front().after.has_value();
        // One row per pass of the program, plotted or not.
        struct Row {
            std::size_t number;
            std::string name;
            double length, before;
            std::optional<double> after;
            std::string curvature_change;
            bool plotted;
        };
        std::vector<Row> rows;
        for (std::size_t i = 0; i < r.passes.size(); ++i) {
            const PassPlots& p = r.passes[i];
            rows.push_back({r.numbers[i], p.name, p.before.length, p.before.time,
                            p.after ? std::optional<double>(p.after->time) : std::nullopt,
                            p.after ? pct(p.before.curvature_avg, p.after->curvature_avg) : "", true});
        }
        for (const PassRow& u : data.unplotted)
            rows.push_back({u.number, u.name, u.length, u.time_before, u.time_after,
                            u.time_after ? pct(u.curvature_before, u.curvature_after) : "", false});
        if (rows.size() > 1) {
            // Worst first: the most time saved (smooth) or the longest time (analyze).
            std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.number < b.number; });
            auto key = [](const Row& w) { return w.after ? w.before - *w.after : w.before; };
            std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) { return key(a) > key(b); });
            out += fmt::format("<h2>Passes ({}), {} first: click one to show it</h2>\n", rows.size(),
                               smoothed ? "most time saved" : "longest time");
            if (!data.unplotted.empty())
                out += fmt::format("<div class=\"hint\">Plotted: the {} passes with the {}; the other {} are listed "
                                   "only.</div>\n",
                                   r.passes.size(), smoothed ? "most time saved" : "longest times",
                                   data.unplotted.size());
            out += "<table id=\"pass-list\">\n<tr><th>pass</th><th>length (mm)</th><th>time (s)</th>";
            out += smoothed ? "<th>time after (s)</th><th>saved (s)</th><th>curv avg change</th></tr>\n" : "</tr>\n";
            double tb = 0, ta = 0;
            for (const Row& w : rows) {
                tb += w.before;
                out += w.plotted ? fmt::format("<tr data-pass=\"{}\">", w.number) : std::string("<tr>");
                out += fmt::format("<td>{}</td><td>{:.3f}</td><td>{:.4f}</td>", xml_escape(w.name), w.length, w.before);
                if (w.after) {
                    ta += *w.after;
                    out += fmt::format("<td>{:.4f}</td><td>{:.4f}</td><td>{}</td>", *w.after, w.before - *w.after,
                                       w.curvature_change);
                }
                out += "</tr>\n";
            }
            out += fmt::format("<tr><td><b>total</b></td><td></td><td>{:.4f}</td>", tb);
            if (smoothed) out += fmt::format("<td>{:.4f}</td><td>{:.4f}</td><td></td>", ta, tb - ta);
            out += "</tr>\n</table>\n";
        }
        out += "<div class=\"hint\"><label><input type=\"checkbox\" id=\"log-scale\"> curvature on a log scale"
               "</label> &nbsp; Plan view: mouse wheel zooms at the cursor, drag pans, double-click resets.</div>\n";
        for (std::size_t i = 0; i < r.passes.size(); ++i) {
            const PassPlots& p = r.passes[i];
            out += fmt::format("<section class=\"pass\" id=\"pass-{}\">\n<h2>{}</h2>\n", r.numbers[i],
                               xml_escape(p.name));
            out += summary_table(data.passes[i], p);
            out += "<div class=\"plots\">\n";
            for (const auto& [id, svg] : p.svgs) {
                const bool is_kappa = id.rfind("kappa-", 0) == 0;
                const bool is_log = is_kappa && id.size() > 4 && id.compare(id.size() - 4, 4, "-log") == 0;
                if (is_kappa) out += fmt::format("<div class=\"{}\">", is_log ? "kappa-log" : "kappa-lin");
                out += svg;
                if (is_kappa) out += "</div>";
            }
            out += "</div>\n</section>\n";
        }
    }
    if (!data.bench.empty()) {
        out += "<p class=\"meta\">The five test cases are built from the paper's descriptions, not its data: "
               "compare the percentages, and only roughly.</p>\n";
        // The charts first: they answer "paper vs optimal" at a glance; the tables hold the numbers.
        out += "<div class=\"plots\">\n";
        for (const auto& [id, svg] : r.bench) out += svg;
        out += "</div>\n";
        out += bench_tables(data);
    }
    out += fmt::format("<script>{}</script>\n</body>\n</html>\n", script);
    return out;
}

void write_html(const std::string& path, const ReportData& data) {
    const std::string page = html(data);
    io::write_file_atomically(path, [&](std::ostream& out) { out << page; });
}

std::vector<std::string> write_svgs(const std::string& dir, const ReportData& data) {
    const Report r = build(data);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw IoError(dir, ec.message());
    std::vector<std::string> written;
    auto put = [&](const std::string& id, const std::string& svg) {
        const std::string path = (std::filesystem::path(dir) / (id + ".svg")).string();
        io::write_file_atomically(path, [&](std::ostream& out) {
            out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" << svg;
        });
        written.push_back(path);
    };
    for (const PassPlots& p : r.passes)
        for (const auto& [id, svg] : p.svgs) put(id, svg);
    for (const auto& [id, svg] : r.bench) put(id, svg);
    return written;
}

}  // namespace tpsmooth::report
