// tpsmooth bench: the paper's experiment (section 4) on tpsmooth's five test
// cases: Table 1 (curvature) and Table 2 (feedrate, plus machining time),
// with the paper's published percentages beside ours.
#include <ctime>
#include <fstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/cases/paper_cases.hpp"
#include "tpsmooth/cases/paper_tables.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/report/html.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::cli {
namespace {

struct BenchArgs {
    std::optional<std::string> json_file;
    std::vector<std::string> methods{"paper", "optimal"};
    std::vector<double> tolerances{0.025, 0.125, 0.25};
    analysis::MetricsOptions metrics;
    std::string report;   // --report FILE.html
    std::string svg_dir;  // --svg DIR
};

struct Row {
    std::string title;
    std::string method;
    double tolerance = 0.0;  // 0: Original
    analysis::PathMetrics m;
    double deviation_certified = 0.0;
    double deviation_sampled = 0.0;
    double cpu_seconds = 0.0;
    int iterations = 0;
    double curvature_pct = 0.0;      // % improvement of the average curvature
    double feedrate_pct = 0.0;       // % improvement of the average feedrate
    double time_saved_pct = 0.0;
    std::optional<cases::PaperRow> paper;
};

double pct(double before, double after) { return before != 0.0 ? 100.0 * (before - after) / before : 0.0; }

std::string paper_pct(const std::optional<cases::PaperRow>& p, bool feed) {
    if (!p) return "-";
    return fmt::format("{:.2f}%", feed ? p->feedrate_pct : p->curvature_pct);
}

std::string tol_label(double t) { return t == 0.0 ? "Original" : fmt::format("R = {:.3f}", t); }

int run_bench(const BenchArgs& args) {
    smooth::SmoothOptions options;
    std::vector<Row> rows;
    for (const cases::TestCase& c : cases::paper_cases()) {
        const analysis::PathMetrics original = analysis::measure(c.path, args.metrics);
        for (const std::string& method_text : args.methods) {
            const auto method = smooth::method_from_name(method_text);
            if (!method) throw InvalidArgument(fmt::format("--methods {}, expected paper or optimal", method_text));
            Row o;
            o.title = c.title;
            o.method = method_text;
            o.m = original;
            o.paper = cases::paper_row(c.title, 0.0);
            rows.push_back(o);
            for (double R : args.tolerances) {
                options.tolerance = R;
                const std::clock_t c0 = std::clock();
                const smooth::SmoothResult r = smooth::smooth_path(c.path, *method, options);
                // The smoother's time only: the metrics below plan the result
                // (about 0.4 ms on case 1, as much as the paper's smoothing)
                // and are the bench's own cost, not the method's.
                const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
                Row row;
                row.title = c.title;
                row.method = method_text;
                row.tolerance = R;
                row.m = analysis::measure(r.path, args.metrics);
                row.cpu_seconds = cpu;
                row.deviation_certified = r.deviation_certified;
                row.deviation_sampled = r.deviation_sampled;
                row.iterations = r.iterations;
                row.curvature_pct = pct(original.curvature_avg, row.m.curvature_avg);
                row.feedrate_pct = -pct(original.feedrate_avg, row.m.feedrate_avg);
                row.time_saved_pct = pct(original.time, row.m.time);
                row.paper = cases::paper_row(c.title, R);
                rows.push_back(row);
            }
        }
    }

    fmt::print("tpsmooth's five test cases are built from the paper's descriptions, not the paper's data\n"
               "(it did not publish them): compare the percentages, and only roughly.\n"
               "Accuracy {} %, precision {}; limits F = {} mm/s, A = {} mm/s^2, J = {} mm/s^3.\n\n",
               options.accuracy * 100, options.precision, args.metrics.limits.feed, args.metrics.limits.accel,
               args.metrics.limits.jerk);
    fmt::print("Table 1: curvature\n");
    fmt::print("{:<24} {:<8} {:<10} {:>14} {:>14} {:>9} {:>9} {:>12} {:>9}\n", "Part", "Method", "Path Tol",
               "Curv Avg 1/mm", "Curv Diff", "% Impr", "Paper %", "Cert dev mm", "CPU s");
    for (const Row& r : rows) {
        const Row* original = &r;
        for (const Row& o : rows)
            if (o.title == r.title && o.tolerance == 0.0) {
                original = &o;
                break;
            }
        const bool orig = r.tolerance == 0.0;
        if (orig && r.method != args.methods.front()) continue;  // one Original row per case
        fmt::print("{:<24} {:<8} {:<10} {:>14.6f} {:>14.7f} {:>8.2f}% {:>9} {:>12} {:>9}\n", r.title,
                   orig ? "" : r.method, tol_label(r.tolerance), r.m.curvature_avg,
                   original->m.curvature_avg - r.m.curvature_avg, r.curvature_pct, paper_pct(r.paper, false),
                   orig ? "-" : fmt::format("{:.6f}", r.deviation_certified),
                   orig ? "-" : fmt::format("{:.3f}", r.cpu_seconds));
    }
    fmt::print("\nTable 2: feedrate and machining time\n");
    fmt::print("{:<24} {:<8} {:<10} {:>12} {:>11} {:>9} {:>9} {:>10} {:>9}\n", "Part", "Method", "Path Tol",
               "Feed mm/s", "Feed Diff", "% Impr", "Paper %", "Time s", "% Saved");
    for (const Row& r : rows) {
        const bool orig = r.tolerance == 0.0;
        if (orig && r.method != args.methods.front()) continue;
        double base = r.m.feedrate_avg;
        for (const Row& o : rows)
            if (o.title == r.title && o.tolerance == 0.0) {
                base = o.m.feedrate_avg;
                break;
            }
        fmt::print("{:<24} {:<8} {:<10} {:>12.1f} {:>11.1f} {:>8.2f}% {:>9} {:>10.4f} {:>8.2f}%\n", r.title,
                   orig ? "" : r.method, tol_label(r.tolerance), r.m.feedrate_avg, r.m.feedrate_avg - base,
                   r.feedrate_pct, paper_pct(r.paper, true), r.m.time, r.time_saved_pct);
    }

    if (!args.report.empty() || !args.svg_dir.empty()) {
        report::ReportData visual{"bench", "Tables 1 and 2 on the five test cases", "", args.metrics.limits,
                                  args.metrics.plan, options.precision, {}, {}, {}};
        for (const Row& r : rows) {
            report::BenchRow b{r.title, r.method, r.tolerance, r.m.curvature_avg, r.curvature_pct, r.m.feedrate_avg,
                               r.feedrate_pct, r.m.time, r.time_saved_pct, r.deviation_certified, r.cpu_seconds,
                               {}, {}, {}, {}};
            if (r.paper) {
                b.paper_curvature_avg = r.paper->curvature_avg;
                b.paper_curvature_pct = r.paper->curvature_pct;
                b.paper_feedrate_avg = r.paper->feedrate_avg;
                b.paper_feedrate_pct = r.paper->feedrate_pct;
            }
            visual.bench.push_back(b);
        }
        if (!args.report.empty()) report::write_html(args.report, visual);
        if (!args.svg_dir.empty()) report::write_svgs(args.svg_dir, visual);
    }
    if (args.json_file) {
        nlohmann::json jrows = nlohmann::json::array();
        for (const Row& r : rows) {
            nlohmann::json j{{"case", r.title},
                             {"method", r.method},
                             {"tolerance", r.tolerance},
                             {"curvature_avg", r.m.curvature_avg},
                             {"curvature_max", r.m.curvature_max},
                             {"improvement_pct", r.curvature_pct},
                             {"deviation_certified", r.deviation_certified},
                             {"deviation_sampled", r.deviation_sampled},
                             {"cpu_seconds", r.cpu_seconds},
                             {"iterations", r.iterations},
                             {"length", r.m.length},
                             {"time", r.m.time},
                             {"feedrate_avg", r.m.feedrate_avg},
                             {"feedrate_improvement_pct", r.feedrate_pct},
                             {"time_saved_pct", r.time_saved_pct}};
            if (r.paper) {
                j["paper_curvature_avg"] = r.paper->curvature_avg;
                j["paper_improvement_pct"] = r.paper->curvature_pct;
                j["paper_feedrate_avg"] = r.paper->feedrate_avg;
                j["paper_feedrate_improvement_pct"] = r.paper->feedrate_pct;
            }
            jrows.push_back(j);
        }
        io::write_file_atomically(*args.json_file,
                                  [&](std::ostream& out) { out << nlohmann::json{{"rows", jrows}}.dump(2) << '\n'; });
        fmt::print("\n{}: wrote {} rows\n", *args.json_file, jrows.size());
    }
    return 0;
}

}  // namespace

void register_bench(CLI::App& app, Action& action) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand("bench", "The paper's experiment: Tables 1 and 2 on the five test cases");
    cmd->add_option("--json", args->json_file, "Also write the rows as JSON to this file");
    cmd->add_option("--methods", args->methods, "Methods to run (paper, optimal)")
        ->delimiter(',')
        ->check(CLI::IsMember({"paper", "optimal"}))
        ->capture_default_str();
    cmd->add_option("--report", args->report, "Also write a self-contained HTML report (tables, charts) to this file");
    cmd->add_option("--svg", args->svg_dir, "Also write the report's charts as SVG files into this folder");
    cmd->add_option("--tolerances", args->tolerances, "Tolerances R (mm)")
        ->delimiter(',')
        ->check(positive_finite)
        ->capture_default_str();
    add_limits_options(*cmd, args->metrics.limits);
    add_plan_options(*cmd, args->metrics.plan);
    cmd->callback([args, &action] { action = [args] { return run_bench(*args); }; });
}

}  // namespace tpsmooth::cli
