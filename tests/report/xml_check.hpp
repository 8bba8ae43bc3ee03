#pragma once
// A small well-formedness check for the report's SVG and HTML: tags nest and
// close, attributes are quoted, text has no raw '<' and only known entities.
// HTML mode allows the void elements the report uses and skips the contents
// of <script> and <style>.
#include <cctype>
#include <string>
#include <vector>

namespace tpsmooth::report::test {

// "" when well-formed, else what is wrong and where.
inline std::string xml_problem(const std::string& doc, bool html = false) {
    std::vector<std::string> open;
    std::size_t i = 0;
    const auto fail = [&](const std::string& what) { return what + " at offset " + std::to_string(i); };
    while (i < doc.size()) {
        const char c = doc[i];
        if (c == '&') {
            const std::size_t semi = doc.find(';', i);
            if (semi == std::string::npos || semi - i > 8) return fail("bare '&'");
            const std::string ent = doc.substr(i + 1, semi - i - 1);
            if (ent != "amp" && ent != "lt" && ent != "gt" && ent != "quot" && ent != "#39" && ent != "nbsp")
                return fail("unknown entity &" + ent + ";");
            i = semi + 1;
            continue;
        }
        if (c == '>') return fail("stray '>' in text");
        if (c != '<') {
            ++i;
            continue;
        }
        if (doc.compare(i, 4, "<!--") == 0) {
            const std::size_t e = doc.find("-->", i);
            if (e == std::string::npos) return fail("unclosed comment");
            i = e + 3;
            continue;
        }
        if (doc.compare(i, 2, "<?") == 0 || doc.compare(i, 2, "<!") == 0) {
            const std::size_t e = doc.find('>', i);
            if (e == std::string::npos) return fail("unclosed declaration");
            i = e + 1;
            continue;
        }
        const bool closing = i + 1 < doc.size() && doc[i + 1] == '/';
        std::size_t j = i + (closing ? 2 : 1);
        std::string name;
        while (j < doc.size() && (std::isalnum(static_cast<unsigned char>(doc[j])) || doc[j] == '-' || doc[j] == ':'))
            name += doc[j++];
        if (name.empty()) return fail("'<' without a tag name");
        // Attributes: name="value" pairs, values without '<'.
        bool self_closing = false;
        while (true) {
            while (j < doc.size() && std::isspace(static_cast<unsigned char>(doc[j]))) ++j;
            if (j >= doc.size()) return fail("unclosed tag <" + name);
            if (doc[j] == '>') break;
            if (doc.compare(j, 2, "/>") == 0) {
                self_closing = true;
                ++j;
                break;
            }
            if (closing) return fail("attribute in closing tag </" + name);
            std::size_t k = j;
            while (k < doc.size() && doc[k] != '=' && doc[k] != '>' && !std::isspace(static_cast<unsigned char>(doc[k])) &&
                   doc[k] != '/')
                ++k;
            if (k == j) return fail("bad attribute in <" + name);
            if (k < doc.size() && doc[k] == '=') {
                if (k + 1 >= doc.size() || doc[k + 1] != '"') return fail("unquoted attribute in <" + name);
                const std::size_t e = doc.find('"', k + 2);
                if (e == std::string::npos) return fail("unclosed attribute value");
                if (doc.substr(k + 2, e - k - 2).find('<') != std::string::npos) return fail("'<' in attribute");
                j = e + 1;
            } else if (!html) {
                return fail("attribute without value in <" + name);
            } else {
                j = k;
            }
        }
        i = j + 1;
        if (closing) {
            if (open.empty() || open.back() != name)
                return fail("</" + name + "> closes <" + (open.empty() ? std::string("nothing") : open.back()) + ">");
            open.pop_back();
        } else if (!self_closing) {
            if (html && (name == "meta" || name == "input" || name == "br")) continue;
            if (html && (name == "script" || name == "style")) {
                const std::size_t e = doc.find("</" + name + ">", i);
                if (e == std::string::npos) return fail("unclosed <" + name + ">");
                i = e + name.size() + 3;
                continue;
            }
            open.push_back(name);
        }
    }
    if (!open.empty()) return "unclosed <" + open.back() + ">";
    return "";
}

}  // namespace tpsmooth::report::test
