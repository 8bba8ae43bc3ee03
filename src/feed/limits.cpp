#include "tpsmooth/feed/limits.hpp"

#include <cmath>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::feed {

void validate(const FeedLimits& limits) {
    auto check = [](const char* name, double value, const char* unit) {
        if (!(value > 0.0) || !std::isfinite(value))
            throw InvalidArgument(fmt::format("{} limit {} {}, expected a positive finite number", name, value, unit));
    };
    check("feed", limits.feed, "mm/s");
    check("acceleration", limits.accel, "mm/s^2");
    check("jerk", limits.jerk, "mm/s^3");
}

}  // namespace tpsmooth::feed
