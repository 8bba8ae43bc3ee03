#pragma once
// Byte offsets to 1-based line and column, for error messages of text readers.

#include <cstddef>
#include <string>
#include <string_view>

namespace tpsmooth::io::detail {

struct TextPosition {
    int line = 1;
    int column = 1;
};

// Line and column of byte `offset` (0-based) in `text`; offsets past the end
// map to the end.
TextPosition position_of(std::string_view text, std::size_t offset);

// Position of the `occurrence`-th (0-based) JSON key "key" (quoted, followed
// by optional space and ':'), or of the start when there is no such key.
TextPosition json_key_position(std::string_view text, std::string_view key, std::size_t occurrence);

// `s` without the blanks (spaces, tabs, carriage returns) at either end.
inline std::string_view trim_blanks(std::string_view s) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!s.empty() && blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && blank(s.back())) s.remove_suffix(1);
    return s;
}

// `text` without a leading UTF-8 byte order mark: Windows editors write one,
// and it is not content (a CSV header, a G-code word, a DXF group code).
inline std::string_view without_bom(std::string_view text) {
    return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// Calls fn(line) for each '\n'-terminated line of `text` (without the '\n';
// a last line without one too, no empty line after a final '\n').
template <class Fn>
void for_each_line(std::string_view text, Fn&& fn) {
    std::size_t begin = 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string_view::npos) end = text.size();
        fn(text.substr(begin, end - begin));
        begin = end + 1;
    }
}

// `s` with every byte outside printable ASCII written as \xHH, so that a
// message quoting binary garbage stays one readable line.
std::string printable(std::string_view s);

}  // namespace tpsmooth::io::detail
