#pragma once
// The visual answer of smooth, analyze and bench: one self-contained HTML
// file (inline SVG, CSS and script, no network access) and the same plots as
// standalone SVG files. Nothing in the library depends on this module.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/feed/limits.hpp"
#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace tpsmooth::report {

// One pass: the original path and, for smooth, the smoothed one with what
// the smoother proved. Plots and figures (curvature, feed plan, deviation)
// are computed by the report from the paths.
struct PassData {
    std::string name;                 // "pass 3 (line 120)"
    BSpline original;
    std::optional<BSpline> smoothed;  // none for analyze
    double tolerance = 0.0;           // R, mm (smooth)
    double deviation_certified = 0.0; // mm, the smoother's proven bound
    double deviation_sampled = 0.0;   // mm
    double cpu_seconds = 0.0;         // the smoother's CPU time
    int iterations = 0;
    std::string note;                 // the smoother's note
    std::size_t number = 0;           // 1-based pass number in the program (0: its place in `passes`)
    // The summary's figures as the command measured them (its planner's
    // time); unset: measured here with the S-curve planner.
    std::optional<analysis::PathMetrics> before = std::nullopt, after = std::nullopt;
};

// A pass listed in the pass table without plots (a program with more passes
// than a report plots): its figures as the command measured them.
struct PassRow {
    std::size_t number = 0;           // 1-based pass number in the program
    std::string name;
    double length = 0.0;              // mm
    double time_before = 0.0;         // s
    std::optional<double> time_after; // s (smooth)
    double curvature_before = 0.0;    // 1/mm, average
    double curvature_after = 0.0;
};

// A row of bench's Tables 1 and 2, with the paper's published numbers.
struct BenchRow {
    std::string case_title;           // "Test Case 1: Simple"
    std::string method;               // "paper", "optimal"
    double tolerance = 0.0;           // mm; 0: Original
    double curvature_avg = 0.0;       // 1/mm
    double curvature_pct = 0.0;       // % improvement
    double feedrate_avg = 0.0;        // mm/s
    double feedrate_pct = 0.0;        // % improvement
    double time = 0.0;                // s
    double time_saved_pct = 0.0;
    double deviation_certified = 0.0; // mm
    double cpu_seconds = 0.0;
    std::optional<double> paper_curvature_avg, paper_curvature_pct, paper_feedrate_avg, paper_feedrate_pct;
};

struct ReportData {
    std::string command;              // "smooth", "analyze" or "bench"
    std::string title;                // page heading, e.g. the input file
    std::string method;               // smoothing method, for smooth
    feed::FeedLimits limits;
    feed::PlanOptions plan;
    int precision = 5;                // samples per span for the curvature average
    std::vector<PassData> passes;     // smooth and analyze: plotted (in program order)
    std::vector<PassRow> unplotted;   // the other passes: in the pass table only
    std::vector<BenchRow> bench;      // bench
};

// Collects a program's passes for a report: at most `max_plotted` keep their
// paths and are plotted (the most time saved for smooth, the longest time for
// analyze; the earlier pass among equals), every other one becomes a row of
// the pass table. A report of a million-line program stays the size of
// `max_plotted` passes, and so does the memory that builds it.
class PassCollector {
public:
    static constexpr std::size_t default_max_plotted = 50;
    explicit PassCollector(ReportData& data, std::size_t max_plotted = default_max_plotted);
    // `row` holds the pass's figures as measured by the caller (row.number
    // is the pass number, also given to pass.number).
    void add(PassData pass, PassRow row);

private:
    ReportData& data_;
    std::size_t max_plotted_;
    std::vector<PassRow> rows_;  // the row of each of data_.passes
};

// The whole page as a string. Throws Error when a pass cannot be planned.
std::string html(const ReportData& data);
// Writes html(data) atomically to `path`. Throws IoError.
void write_html(const std::string& path, const ReportData& data);
// Writes every plot of the report as a standalone SVG file into `dir`
// (created when missing), named <plot id>.svg. Returns the paths written.
// Throws IoError.
std::vector<std::string> write_svgs(const std::string& dir, const ReportData& data);

}  // namespace tpsmooth::report
