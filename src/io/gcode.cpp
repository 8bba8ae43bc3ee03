// G-code reader, public face: GcodeLineReader and read_gcode over the
// reader in io/gcode/reader.hpp.

#include "io/gcode/reader.hpp"

namespace tpsmooth::io {

GcodeLineReader::GcodeLineReader(const std::string& file_name, const ReadOptions& options,
                                 std::function<void(GcodeItem&&)> emit)
    : reader_(std::make_unique<Reader>(file_name, options, std::move(emit))) {}

GcodeLineReader::~GcodeLineReader() = default;

void GcodeLineReader::line(std::string_view text) { reader_->line(text); }
void GcodeLineReader::finish() { reader_->finish(); }
std::string GcodeLineReader::units() const { return reader_->units(); }

namespace {

// Appends items to a whole program.
std::function<void(GcodeItem&&)> collect_into(Program& program) {
    return [&program](GcodeItem&& item) {
        if (auto* v = std::get_if<VerbatimLine>(&item)) {
            program.items.emplace_back(std::move(*v));
        } else if (auto* b = std::get_if<ExpansionBegin>(&item)) {
            program.items.emplace_back(std::move(*b));
        } else if (std::holds_alternative<ExpansionEnd>(item)) {
            program.items.emplace_back(ExpansionEnd{});
        } else {
            program.items.emplace_back(PassRef{program.passes.size()});
            program.passes.push_back(std::move(std::get<Pass>(item)));
        }
    };
}

}  // namespace

Program read_gcode(std::string_view text, const std::string& file_name, const ReadOptions& options) {
    Program program;
    GcodeLineReader reader(file_name, options, collect_into(program));
    detail::for_each_line(text, [&](std::string_view line) { reader.line(line); });
    reader.finish();
    program.units = reader.units();
    return program;
}

void read_gcode(std::istream& in, const std::string& file_name, const ReadOptions& options,
                const std::function<void(GcodeItem&&)>& emit, const std::function<void(std::size_t)>& bytes_read,
                std::size_t chunk_bytes) {
    GcodeLineReader reader(file_name, options, emit);
    // A line is assembled in `line` only when it straddles two chunks; a
    // line longer than the limit is refused before it is all in memory.
    const std::size_t chunk = std::max<std::size_t>(chunk_bytes, 1);
    std::vector<char> buffer(chunk);
    std::string line;
    std::size_t total = 0;  // bytes before the current chunk
    const std::size_t limit = options.max_line_length + 1;  // + '\r'
    while (in) {
        in.read(buffer.data(), static_cast<std::streamsize>(chunk));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (got == 0) break;
        std::string_view data(buffer.data(), got);
        std::size_t begin = 0;
        while (begin < data.size()) {
            const std::size_t end = data.find('\n', begin);
            if (end == std::string_view::npos) {
                line.append(data.substr(begin));
                if (line.size() > limit) reader.line(line);  // throws: too long
                break;
            }
            if (line.empty()) {
                reader.line(data.substr(begin, end - begin));
            } else {
                line.append(data.substr(begin, end - begin));
                reader.line(line);
                line.clear();
            }
            begin = end + 1;
            if (bytes_read) bytes_read(total + begin);
        }
        total += got;
    }
    if (in.bad()) throw IoError(file_name, "reading failed");
    if (!line.empty()) {
        reader.line(line);
        if (bytes_read) bytes_read(total);
    }
    reader.finish();
}

}  // namespace tpsmooth::io
