#include "io/gcode/codes.hpp"

#include <fmt/core.h>

namespace tpsmooth::io::detail {

const char* const expected_g_words =
    "expected one of G0 G1 G2 G3 G5 G5.1 G5.2 G5.3 G33 G33.1 G38.2-G38.5 G73 G74 G76 G81-G89 or a non-motion word "
    "(G4 G8 G10 G17 G18 G19 G20 G21 G28 G28.1 G30 G30.1 G40 G41 G41.1 G42 G42.1 G43 G43.1 G43.2 G49 G52 G53 "
    "G54-G59.3 G61 G61.1 G64 G80 G90 G91 G90.1 G91.1 G92 G92.1 G92.2 G92.3 G93 G94 G95 G96 G97 G98 G99)";

std::string code_name(char letter, int code10) {
    return code10 % 10 == 0 ? fmt::format("{}{}", letter, code10 / 10)
                            : fmt::format("{}{}.{}", letter, code10 / 10, code10 % 10);
}

std::optional<std::string> unsupported_g_reason(int c) {
    switch (c) {
        case 0: case 10: case 20: case 30: case 50: case 51: case 52: case 53:
        case 40: case 170: case 180: case 190: case 200: case 210: case 280: case 300:
        case 281: case 301: case 400: case 430: case 431: case 432: case 490: case 530:
        case 540: case 550: case 560: case 570: case 580: case 590: case 591: case 592: case 593:
        case 610: case 611: case 640: case 800: case 900: case 910: case 901: case 911:
        case 940: case 950: case 960: case 970: case 980: case 990:
        // Copied where they move (their end followed), or followed as offsets.
        case 330: case 331: case 382: case 383: case 384: case 385: case 410: case 420: case 411: case 421:
        case 730: case 740: case 760: case 810: case 820: case 830: case 840: case 850:
        case 860: case 870: case 880: case 890: case 100: case 520: case 920: case 921: case 922: case 923:
        case 930: case 80:
            return std::nullopt;
        case 70: return "lathe diameter mode";
        case 171: case 181: case 191: return "UVW plane";
        default: return "unknown";
    }
}

std::optional<ModalGroup> g_modal_group(int c) {
    switch (c) {
        case 40: case 100: case 280: case 281: case 300: case 301: case 520: case 530: case 920: case 921: case 922: case 923:
            return ModalGroup{0, "non-modal"};
        case 170: case 180: case 190: case 171: case 181: case 191: return ModalGroup{2, "plane selection"};
        case 900: case 910: return ModalGroup{3, "distance mode"};
        case 901: case 911: return ModalGroup{4, "arc distance mode"};
        case 930: case 940: case 950: return ModalGroup{5, "feed rate mode"};
        case 200: case 210: return ModalGroup{6, "units"};
        case 400: case 410: case 411: case 420: case 421: return ModalGroup{7, "cutter compensation"};
        case 430: case 431: case 432: case 490: return ModalGroup{8, "tool length offset"};
        case 980: case 990: return ModalGroup{10, "canned cycle return mode"};
        case 540: case 550: case 560: case 570: case 580: case 590: case 591: case 592: case 593:
            return ModalGroup{12, "coordinate system"};
        case 610: case 611: case 640: return ModalGroup{13, "path control mode"};
        case 960: case 970: return ModalGroup{14, "spindle speed mode"};
        case 70: case 80: return ModalGroup{15, "lathe diameter mode"};
        default: return std::nullopt;
    }
}

std::optional<ModalGroup> m_modal_group(int c) {
    if (c >= 1000 && c <= 1990) return ModalGroup{10, "user-defined"};
    switch (c) {
        case 0: case 10: case 20: case 300: case 600: return ModalGroup{4, "stopping"};
        case 620: case 630: case 640: case 650: case 660: case 670: case 680: return ModalGroup{5, "I/O"};
        case 60: case 610: return ModalGroup{6, "tool change"};
        case 30: case 40: case 50: case 190: return ModalGroup{7, "spindle"};
        case 70: case 80: case 90: return ModalGroup{8, "coolant"};
        case 480: case 490: case 500: case 510: case 520: case 530: return ModalGroup{9, "override switches"};
        default: return std::nullopt;
    }
}

}  // namespace tpsmooth::io::detail
