#include "usage.hpp"

#include <cmath>
#include <regex>
#include <string_view>
#include <vector>

#include <fmt/core.h>

namespace tpsmooth::cli {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t from = 0;
    for (std::size_t at = s.find(sep); at != std::string::npos; at = s.find(sep, from)) {
        out.push_back(s.substr(from, at - from));
        from = at + 1;
    }
    out.push_back(s.substr(from));
    return out;
}

std::string join(const std::vector<std::string>& items, const std::string& sep, const std::string& last) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i)
        out += (i == 0 ? "" : i + 1 == items.size() ? last : sep) + items[i];
    return out;
}

// "{a,b->1,c}": its names a, b, c.
std::vector<std::string> set_items(const std::string& set) {
    std::vector<std::string> items = split(set.substr(1, set.size() - 2), ',');
    for (std::string& item : items) item = item.substr(0, item.find("->"));
    return items;
}

// The word that stands for an option's value: the type name the command
// gave it, the names of a set of values, N for a whole number, NUMBER or PATH.
std::string value_word(const CLI::Option& opt) {
    const std::vector<std::string> parts = split(opt.get_type_name(), ':');
    for (std::size_t i = 1; i < parts.size(); ++i)
        if (parts[i].size() >= 2 && parts[i].front() == '{' && parts[i].back() == '}')
            return join(set_items(parts[i]), "|", "|");
    const std::string& base = parts.front();
    if (base == "INT" || base == "UINT") return "N";
    if (base == "FLOAT") return "NUMBER";
    if (base == "TEXT") {
        if (parts.size() > 1 && parts[1] == "FORMAT") return "FORMAT";
        return "PATH";
    }
    return base;
}

class PlainFormatter : public CLI::Formatter {
public:
    std::string make_option_opts(const CLI::Option* opt) const override {
        if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
        std::string out;
        const std::string word = value_word(*opt);
        if (opt->get_type_size() != 0 && opt->nonpositional() && !word.empty()) {
            out += " " + word;
            const bool list = opt->get_expected_max() == CLI::detail::expected_max_vector_size;
            if (list) out += ",...";
            std::string def = opt->get_default_str();
            if (def.size() >= 2 && def.front() == '[' && def.back() == ']') def = def.substr(1, def.size() - 2);
            if (!def.empty()) out += "=" + def;
            if (opt->get_required()) out += " (required)";
        }
        for (const CLI::Option* other : opt->get_excludes()) out += " (not with " + other->get_name() + ")";
        for (const CLI::Option* other : opt->get_needs()) out += " (with " + other->get_name() + ")";
        return out;
    }
};

// A bound as a person writes it: 180, not 180.000000; a type's largest
// value is no bound a user gave.
std::string bound_text(const std::string& s) {
    if (s == "18446744073709551615" || s == "9223372036854775807" || s == "4294967295" || s == "2147483647")
        return {};
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') return s;
    return fmt::format("{:g}", v);
}

}  // namespace

std::shared_ptr<CLI::Formatter> plain_formatter() { return std::make_shared<PlainFormatter>(); }

std::string plain_message(const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg)
        if (c == '\n') c = ' ';
    std::smatch m;
    // Validators: "NAME: MESSAGE".
    static const std::regex range(R"(^(\S+): Value (\S+) not in range (\S+) to (\S+)$)");
    if (std::regex_match(msg, m, range)) {
        const std::string lo = bound_text(m[3]), hi = bound_text(m[4]);
        return hi.empty() ? fmt::format("{}: '{}', expected a number of at least {}", m[1].str(), m[2].str(), lo)
                          : fmt::format("{}: '{}', expected a number from {} to {}", m[1].str(), m[2].str(), lo, hi);
    }
    static const std::regex member(R"(^(\S+): (.*) not in (\{.*\})$)");
    if (std::regex_match(msg, m, member))
        return fmt::format("{}: '{}', expected {}", m[1].str(), m[2].str(), join(set_items(m[3]), ", ", " or "));
    static const std::regex mapped(R"(^(\S+): Check (.*) value in (\{.*?\}) OR \{.*\} FAILED$)");
    if (std::regex_match(msg, m, mapped))
        return fmt::format("{}: '{}', expected {}", m[1].str(), m[2].str(), join(set_items(m[3]), ", ", " or "));
    // Counts of values.
    static const std::regex at_most(R"(^(\S+): At Most (\d+) required but received (\d+)$)");
    if (std::regex_match(msg, m, at_most))
        return fmt::format("{} given {} times, expected {}", m[1].str(), m[3].str(),
                           m[2].str() == "1" ? std::string("once") : "at most " + m[2].str() + " times");
    static const std::regex at_least(R"(^(\S+): At least (\d+) required but received (\d+)$)");
    if (std::regex_match(msg, m, at_least))
        return fmt::format("{}: {} value(s), expected at least {}", m[1].str(), m[3].str(), m[2].str());
    static const std::regex missing(R"(^(\S+): (\d+) required \S+ missing$)");
    if (std::regex_match(msg, m, missing))
        return fmt::format("{} without its value, expected {}", m[1].str(),
                           m[2].str() == "1" ? std::string("a value after it") : m[2].str() + " values after it");
    static const std::regex convert(R"(^Could not convert: (\S+) = (.*)$)");
    if (std::regex_match(msg, m, convert))
        return fmt::format("{}: '{}' is not a value it takes", m[1].str(), m[2].str());
    static const std::regex excludes(R"(^(\S+) excludes (\S+)$)");
    if (std::regex_match(msg, m, excludes))
        return fmt::format("{} and {} cannot be given together", m[1].str(), m[2].str());
    return msg;
}

}  // namespace tpsmooth::cli
