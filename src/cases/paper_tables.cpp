#include "tpsmooth/cases/paper_tables.hpp"

#include <array>
#include <cmath>

namespace tpsmooth::cases {
namespace {

// Tables 1 and 2 of the paper, row by row.
constexpr std::array<PaperRow, 20> rows{{
    {"Test Case 1: Simple", 0.0, 0.040314, 0.00, 195.0, 0.00},
    {"Test Case 1: Simple", 0.025, 0.040154, 0.39, 195.1, 0.07},
    {"Test Case 1: Simple", 0.125, 0.039588, 1.80, 195.4, 0.22},
    {"Test Case 1: Simple", 0.25, 0.038976, 3.32, 195.4, 0.21},
    {"Test Case 2: Medium", 0.0, 0.14091, 0.00, 180.8, 0.00},
    {"Test Case 2: Medium", 0.025, 0.140219, 0.49, 180.9, 0.03},
    {"Test Case 2: Medium", 0.125, 0.137186, 2.64, 181.1, 0.14},
    {"Test Case 2: Medium", 0.25, 0.133279, 5.42, 186.2, 3.00},
    {"Test Case 3: Complex", 0.0, 0.564505, 0.00, 52.3, 0.00},
    {"Test Case 3: Complex", 0.025, 0.557309, 1.27, 52.4, 0.26},
    {"Test Case 3: Complex", 0.125, 0.53213, 5.74, 53.8, 2.93},
    {"Test Case 3: Complex", 0.25, 0.510896, 9.50, 54.8, 4.84},
    {"Test Case 4: Snow Tire", 0.0, 0.296756, 0.00, 71.4, 0.00},
    {"Test Case 4: Snow Tire", 0.025, 0.295998, 0.26, 72.6, 1.63},
    {"Test Case 4: Snow Tire", 0.125, 0.292879, 1.31, 72.9, 2.01},
    {"Test Case 4: Snow Tire", 0.25, 0.288374, 2.82, 73.0, 2.17},
    {"Test Case 5: Line", 0.0, 0.093916, 0.00, 73.1, 0.00},
    {"Test Case 5: Line", 0.025, 0.08424, 10.30, 74.9, 2.45},
    {"Test Case 5: Line", 0.125, 0.04706, 49.89, 91.9, 25.74},
    {"Test Case 5: Line", 0.25, 0.005922, 93.69, 299.5, 309.58},
}};

}  // namespace

std::optional<PaperRow> paper_row(const std::string& title, double tolerance) {
    for (const PaperRow& r : rows)
        if (title == r.title && std::abs(r.tolerance - tolerance) < 1e-12) return r;
    return std::nullopt;
}

}  // namespace tpsmooth::cases
