#pragma once
// Numbers in text formats (CSV fields, DXF values), read the same way.

#include <optional>
#include <string_view>

namespace tpsmooth::io::detail {

// The whole of `s` as a decimal number (a leading '+' allowed, exponents
// too), or std::nullopt. Out of range (1e400, 1e-400) gives strtod's +-HUGE_VAL
// (the caller's "not finite" check then names it) or 0.
std::optional<double> parse_real(std::string_view s);

}  // namespace tpsmooth::io::detail
