#include "io/numbers.hpp"

#include <charconv>
#include <cstdlib>
#include <string>

namespace tpsmooth::io::detail {

std::optional<double> parse_real(std::string_view s) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ptr != s.data() + s.size() || s.empty()) return std::nullopt;
    if (ec == std::errc::result_out_of_range) return std::strtod(std::string(s).c_str(), nullptr);
    if (ec != std::errc()) return std::nullopt;
    return v;
}

}  // namespace tpsmooth::io::detail
