#include "io/gcode/parameters.hpp"

#include <algorithm>

namespace tpsmooth::io::detail {

namespace {

// Numbered parameters the machine fills: probe results (#5061-#5070), the
// stored home positions and offsets (#5161-#5390, persistent), M66's input
// (#5399) and the tool table's data (#5400-#5413).
bool machine_filled(int n) {
    return (n >= 5061 && n <= 5070) || (n >= 5161 && n <= 5390) || (n >= 5399 && n <= 5413);
}

}  // namespace

Parameters::Parameters() : numbered_(count) {
    for (int n = 0; n < count; ++n) numbered_[static_cast<std::size_t>(n)].runtime = machine_filled(n);
}

Value Parameters::number(int n) const {
    if (computed_number) {
        if (auto v = computed_number(n)) return *v;
    }
    return numbered_.at(static_cast<std::size_t>(n));
}

void Parameters::set_number(int n, Value v) { numbered_.at(static_cast<std::size_t>(n)) = v; }

std::optional<Value> Parameters::named(const std::string& name) const {
    if (computed_name) {
        if (auto v = computed_name(name)) return v;
    }
    const std::map<std::string, Value>& scope =
        is_global(name) ? globals_ : frames_.empty() ? main_locals_ : frames_.back().locals;
    const auto it = scope.find(name);
    if (it == scope.end()) return std::nullopt;
    return it->second;
}

void Parameters::set_named(const std::string& name, Value v) {
    std::map<std::string, Value>& scope =
        is_global(name) ? globals_ : frames_.empty() ? main_locals_ : frames_.back().locals;
    scope[name] = v;
}

void Parameters::call(const std::vector<Value>& args) {
    Frame frame;
    frame.saved.assign(numbered_.begin() + 1, numbered_.begin() + 31);
    frames_.push_back(std::move(frame));
    for (std::size_t k = 0; k < 30; ++k) numbered_[k + 1] = k < args.size() ? args[k] : Value{};
}

void Parameters::leave() {
    if (frames_.empty()) return;
    std::copy(frames_.back().saved.begin(), frames_.back().saved.end(), numbered_.begin() + 1);
    frames_.pop_back();
}

void Parameters::forget_all() {
    for (Value& v : numbered_) v.runtime = true;
    for (auto* scope : {&globals_, &main_locals_}) {
        for (auto& [name, v] : *scope) v.runtime = true;
    }
    for (Frame& f : frames_) {
        for (Value& v : f.saved) v.runtime = true;
        for (auto& [name, v] : f.locals) v.runtime = true;
    }
}

}  // namespace tpsmooth::io::detail
