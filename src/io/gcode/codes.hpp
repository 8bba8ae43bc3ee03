#pragma once
// RS274NGC's G and M codes as the G-code reader knows them: their names,
// which G codes it refuses and why, and the modal groups a line may hold one
// code of. Codes are ten times the number (G5.2 -> 52), as code_times_ten
// gives them. Internal to io.

#include <optional>
#include <string>

namespace tpsmooth::io::detail {

// "G5.2" or "M61".
std::string code_name(char letter, int code10);
inline std::string g_name(int code10) { return code_name('G', code10); }

// The message tail naming every G code the reader accepts.
extern const char* const expected_g_words;

// Why a G code is refused ("canned cycle", "unknown", ...), or nullopt when
// the reader accepts it.
std::optional<std::string> unsupported_g_reason(int code10);

// LinuxCNC's G-code reference, "Modal Groups": a line with two codes of one
// group stops the interpreter ("Two g codes used from same modal group"),
// the same code twice included. The motion group (1) is not listed: the
// reader checks motion words itself.
struct ModalGroup {
    int number;        // 0 .. 15, as LinuxCNC numbers them
    const char* name;  // "units", "coolant", ...
};
constexpr int modal_group_count = 16;
std::optional<ModalGroup> g_modal_group(int code10);
std::optional<ModalGroup> m_modal_group(int code10);

}  // namespace tpsmooth::io::detail
