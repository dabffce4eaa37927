// Label-table files: see label_table_file.h.
#include "common/core/label_table_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"

namespace hso_tools {

hso_transfer_function_desc LabelTable::desc() const {
    hso_transfer_function_desc d{};
    d.rgba = rgba.data();
    d.entry_count = uint32_t(rgba.size() / 4);
    d.labels = 1;
    return d;
}

namespace {

// A whole number token in [lo, hi], or a ToolError naming what it is.
long whole(const std::string &token, long lo, long hi, const std::string &where, const char *what) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(token.c_str(), &end, 10);
    if (token.empty() || *end != '\0' || errno != 0)
        throw ToolError(where + ": " + what + " '" + token + "' is not a whole number");
    if (v < lo || v > hi)
        throw ToolError(where + ": " + what + " " + token + " is outside " + std::to_string(lo) + " .. " + std::to_string(hi));
    return v;
}

double number(const std::string &token, double lo, double hi, const std::string &where, const char *what) {
    char *end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0' || !std::isfinite(v))
        throw ToolError(where + ": " + what + " '" + token + "' is not a number");
    if (v < lo || v > hi)
        throw ToolError(where + ": " + what + " " + token + " is outside " + std::to_string(int(lo)) + " .. " +
                        std::to_string(int(hi)));
    return v;
}

}  // namespace

LabelTable parse_label_table(const std::string &text, const std::string &source, double opacity_scale) {
    std::vector<LabelEntry> entries;
    std::vector<uint32_t> line_of;  // line of each listed label, for duplicates
    std::istringstream in(text);
    std::string line;
    uint32_t number_of_line = 0, largest = 0;
    const long max_label = long(HSO_MAX_TRANSFER_FUNCTION_ENTRIES) - 1;
    while (std::getline(in, line)) {
        ++number_of_line;
        const std::string where = source + ":" + std::to_string(number_of_line);
        // '#' starts a comment, except inside a quoted ITK-SNAP name ("Label #1").
        bool quoted = false;
        for (size_t i = 0; i < line.size(); ++i) {
            if (line[i] == '"') quoted = !quoted;
            if (line[i] == '#' && !quoted) {
                line.resize(i);
                break;
            }
        }
        if (!line.empty() && line.back() == '\r') line.pop_back();
        LabelEntry e{};
        const size_t quote = line.find('"');
        if (quote != std::string::npos) {
            // ITK-SNAP: index R G B A visible mesh "name"
            const size_t closing = line.find('"', quote + 1);
            if (closing == std::string::npos) throw ToolError(where + ": the label name's closing quote is missing");
            e.name = line.substr(quote + 1, closing - quote - 1);
            std::istringstream fields(line.substr(0, quote));
            std::vector<std::string> f;
            for (std::string t; fields >> t;) f.push_back(t);
            if (f.size() != 7)
                throw ToolError(where + ": expected 'index R G B A visible mesh \"name\"' (ITK-SNAP), found " +
                                std::to_string(f.size()) + " values before the name");
            e.label = uint32_t(whole(f[0], 0, max_label, where, "label"));
            for (int c = 0; c < 3; ++c) e.rgba[c] = float(whole(f[1 + c], 0, 255, where, "colour") / 255.0);
            e.rgba[3] = float(number(f[4], 0, 1, where, "opacity"));
            e.visible = whole(f[5], 0, 1, where, "visible flag") == 1;
        } else {
            // 3D Slicer: index name R G B A
            std::istringstream fields(line);
            std::vector<std::string> f;
            for (std::string t; fields >> t;) f.push_back(t);
            if (f.empty()) continue;
            if (f.size() != 6)
                throw ToolError(where + ": expected 'index name R G B A' (3D Slicer colour table, 0 .. 255), found " +
                                std::to_string(f.size()) + " fields");
            e.label = uint32_t(whole(f[0], 0, max_label, where, "label"));
            e.name = f[1];
            for (int c = 0; c < 3; ++c) e.rgba[c] = float(whole(f[2 + c], 0, 255, where, "colour") / 255.0);
            e.rgba[3] = float(whole(f[5], 0, 255, where, "opacity") / 255.0);
            e.visible = true;
        }
        for (size_t i = 0; i < entries.size(); ++i)
            if (entries[i].label == e.label)
                throw ToolError(where + ": label " + std::to_string(e.label) + " is listed twice (first on line " +
                                std::to_string(line_of[i]) + ")");
        entries.push_back(e);
        line_of.push_back(number_of_line);
        largest = e.label > largest ? e.label : largest;
    }
    if (entries.empty()) throw ToolError(source + ": no labels (lines 'index name R G B A')");
    LabelTable t;
    t.rgba.assign(4 * size_t(largest + 1), 0.0f);
    for (const LabelEntry &e : entries) {
        float *c = &t.rgba[4 * size_t(e.label)];
        for (int k = 0; k < 3; ++k) c[k] = e.rgba[k];
        c[3] = e.visible ? float(std::fmin(1.0, double(e.rgba[3]) * opacity_scale)) : 0.0f;
        ++t.listed;
        t.visible += c[3] > 0.0f;
    }
    t.entries = std::move(entries);
    return t;
}

LabelTable load_label_table(const std::string &path, double opacity_scale) {
    RegularFile in = open_regular_file(path);
    if (in.size > kMaxTransferFunctionBytes)
        throw ToolError(path + ": " + std::to_string(in.size) + " bytes, more than the " +
                        std::to_string(kMaxTransferFunctionBytes) + " a label-table file may have");
    std::string text(size_t(kMaxTransferFunctionBytes) + 1, '\0');
    const size_t n = std::fread(&text[0], 1, text.size(), in.file.get());
    if (std::ferror(in.file.get())) throw ToolError(path + ": read error");
    if (n > kMaxTransferFunctionBytes)
        throw ToolError(path + ": more than the " + std::to_string(kMaxTransferFunctionBytes) +
                        " bytes a label-table file may have");
    text.resize(n);
    return parse_label_table(text, path, opacity_scale);
}

}  // namespace hso_tools
