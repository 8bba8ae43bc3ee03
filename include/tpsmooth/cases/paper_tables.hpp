#pragma once
// The published Tables 1 and 2 of Naseath & Red (2008), as data, for `bench`
// to print beside tpsmooth's own results. Checked against the paper's text
// (shared/seed/paper-tables.json holds the same numbers).

#include <optional>
#include <string>

namespace tpsmooth::cases {

struct PaperRow {
    const char* title;       // "Test Case 1: Simple"
    double tolerance;        // mm; 0 = Original
    double curvature_avg;    // Table 1, 1/mm
    double curvature_pct;    // Table 1, % Improvement
    double feedrate_avg;     // Table 2, mm/s
    double feedrate_pct;     // Table 2, % Feedrate Improvement
};

// The row for a case title and tolerance, if the paper has one.
std::optional<PaperRow> paper_row(const std::string& title, double tolerance);

}  // namespace tpsmooth::cases
