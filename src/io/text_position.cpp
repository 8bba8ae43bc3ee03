#include "io/text_position.hpp"

#include <string>

namespace tpsmooth::io::detail {

TextPosition position_of(std::string_view text, std::size_t offset) {
    TextPosition p;
    const std::size_t end = offset < text.size() ? offset : text.size();
    for (std::size_t i = 0; i < end; ++i) {
        if (text[i] == '\n') {
            ++p.line;
            p.column = 1;
        } else {
            ++p.column;
        }
    }
    return p;
}

TextPosition json_key_position(std::string_view text, std::string_view key, std::size_t occurrence) {
    std::string quoted;
    quoted.reserve(key.size() + 2);
    quoted.push_back('"');
    quoted.append(key);
    quoted.push_back('"');
    std::size_t from = 0;
    std::size_t seen = 0;
    while (true) {
        const std::size_t at = text.find(quoted, from);
        if (at == std::string_view::npos) return {};
        std::size_t k = at + quoted.size();
        while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '\r' || text[k] == '\n')) ++k;
        if (k < text.size() && text[k] == ':') {
            if (seen == occurrence) return position_of(text, at);
            ++seen;
        }
        from = at + 1;
    }
}

std::string printable(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 0x20 && u < 0x7f) {
            out += c;
        } else {
            static constexpr char hex[] = "0123456789abcdef";
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 15];
        }
    }
    return out;
}

}  // namespace tpsmooth::io::detail
