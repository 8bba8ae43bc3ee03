#pragma once
// Byte offsets to 1-based line and column, for error messages of text readers.

#include <cstddef>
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

}  // namespace tpsmooth::io::detail
