#include "common/core/transfer_function_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/core/datasets.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_tools {

std::vector<ControlPoint> parse_transfer_function(const std::string &text, const std::string &source) {
    std::vector<ControlPoint> points;
    std::istringstream in(text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        const size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        std::istringstream fields(line);
        std::vector<std::string> words;
        for (std::string w; fields >> w;) words.push_back(w);
        if (words.empty()) continue;
        const std::string where = source + ":" + std::to_string(number);
        if (words.size() != 5)
            throw ToolError(where + ": expected 'scalar r g b a', got " + std::to_string(words.size()) + " fields");
        double v[5];
        for (int i = 0; i < 5; ++i) {
            char *end = nullptr;
            v[i] = std::strtod(words[i].c_str(), &end);
            // The whole word must be the number (a NUL byte inside it must not end it early).
            if (end != words[i].c_str() + words[i].size() || !std::isfinite(v[i]))
                throw ToolError(where + ": '" + words[i] + "' is not a finite number");
        }
        for (int i = 1; i < 5; ++i)
            if (v[i] < 0.0 || v[i] > 1.0)
                throw ToolError(where + ": colour and opacity must lie in [0, 1], got " + words[i]);
        if (!points.empty() && v[0] < points.back().scalar)
            throw ToolError(where + ": scalar " + words[0] + " is smaller than the previous point's");
        points.push_back({v[0], {float(v[1]), float(v[2]), float(v[3]), float(v[4])}});
    }
    if (points.empty()) throw ToolError(source + ": no control points");
    return points;
}

std::vector<ControlPoint> load_transfer_function(const std::string &preset_or_path) {
    if (const Preset *p = find_preset(preset_or_path))
        return parse_transfer_function(p->points, std::string("preset ") + p->name);
    RegularFile in;
    try {
        in = open_regular_file(preset_or_path);
    } catch (const ToolError &e) {
        throw ToolError("'" + preset_or_path + "' is neither a preset (see --list-presets) nor a readable file: " + e.what());
    }
    // Bounded by the size fstat gave and by the cap: a file that grows while it is read (or
    // lies about its size) is cut at the cap and refused, never read until memory runs out.
    if (in.size > kMaxTransferFunctionBytes)
        throw ToolError(preset_or_path + ": " + std::to_string(in.size) + " bytes, more than the " +
                        std::to_string(kMaxTransferFunctionBytes) + " a transfer-function file may have");
    std::string text(size_t(kMaxTransferFunctionBytes) + 1, '\0');
    const size_t n = std::fread(&text[0], 1, text.size(), in.file.get());
    if (std::ferror(in.file.get())) throw ToolError(preset_or_path + ": read error");
    if (n > kMaxTransferFunctionBytes)
        throw ToolError(preset_or_path + ": more than the " + std::to_string(kMaxTransferFunctionBytes) +
                        " bytes a transfer-function file may have");
    text.resize(n);
    return parse_transfer_function(text, preset_or_path);
}

namespace {

// The function sampled at `entries` evenly spaced scalars from lo to hi.
TransferTable bake_window(const std::vector<ControlPoint> &points, float lo, float hi, uint32_t entries) {
    TransferTable t;
    t.lo = lo;
    t.hi = hi;
    t.rgba.resize(size_t(entries) * 4);
    size_t seg = 0;
    for (uint32_t i = 0; i < entries; ++i) {
        const double s = t.lo + (double(t.hi) - t.lo) * i / double(entries - 1);
        while (seg + 1 < points.size() && points[seg + 1].scalar <= s) ++seg;
        const ControlPoint &a = points[seg];
        const ControlPoint &b = seg + 1 < points.size() ? points[seg + 1] : a;
        const double span = b.scalar - a.scalar;
        const double f = span > 0.0 ? (s - a.scalar) / span : 0.0;
        for (int c = 0; c < 4; ++c) {
            const double v = a.rgba[c] + f * (b.rgba[c] - a.rgba[c]);
            t.rgba[size_t(i) * 4 + c] = float(v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v));
        }
    }
    return t;
}

// The narrowest change of the function (consecutive points of different colour or opacity) that
// reaches into [lo, hi]: its width (0 for a step), and where it is. False if there is none.
bool narrowest_change(const std::vector<ControlPoint> &points, double lo, double hi, double *width,
                      double *at) {
    bool found = false;
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        const ControlPoint &a = points[i], &b = points[i + 1];
        if (b.scalar < lo || a.scalar > hi) continue;
        bool changes = false;
        for (int c = 0; c < 4; ++c) changes = changes || a.rgba[c] != b.rgba[c];
        if (!changes) continue;
        if (!found || b.scalar - a.scalar < *width) {
            *width = b.scalar - a.scalar;
            *at = a.scalar;
        }
        found = true;
    }
    return found;
}

// The scalar distance between entries, and whether it is too coarse for the function over the
// values [lo, hi] (see fit_transfer_function).
bool too_coarse(const std::vector<ControlPoint> &points, const TransferTable &t, double lo, double hi,
                double *step, double *width, double *at) {
    *step = (double(t.hi) - double(t.lo)) / double(t.rgba.size() / 4 > 1 ? t.rgba.size() / 4 - 1 : 1);
    return *step > 1.0 && narrowest_change(points, lo, hi, width, at) && *width < 2.0 * *step;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

TransferTable bake_transfer_function(const std::vector<ControlPoint> &points, uint32_t entries) {
    const float lo = float(points.front().scalar);
    float hi = float(points.back().scalar);
    if (!(hi > lo)) hi = lo + 1.0f;
    return bake_window(points, lo, hi, entries);
}

TransferTable fit_transfer_function(const std::vector<ControlPoint> &points, double value_lo, double value_hi,
                                    const std::string &source, std::vector<std::string> *notes,
                                    uint32_t entries) {
    TransferTable t = bake_transfer_function(points, entries);
    // A window that is not a float range is left for the engine to refuse, as it always was.
    if (!std::isfinite(t.lo) || !std::isfinite(t.hi) || entries < 2) return t;
    double step, width = 0.0, at = 0.0;
    if (!too_coarse(points, t, value_lo, value_hi, &step, &width, &at)) return t;
    // The part of the points' range the values reach, at least one value wide (and inside the
    // points' range, which is wider than that here since its entries are more than one apart).
    const double first = points.front().scalar, last = points.back().scalar;
    double lo = value_lo > first ? value_lo : first, hi = value_hi < last ? value_hi : last;
    if (!(hi - lo >= 1.0)) {
        const double centre = 0.5 * (lo + hi);
        lo = centre - 0.5 < first ? first : (centre + 0.5 > last ? last - 1.0 : centre - 0.5);
        hi = lo + 1.0;
    }
    std::vector<std::string> ignored;
    if (!notes) notes = &ignored;
    if (hi - lo < double(t.hi) - double(t.lo)) {
        notes->push_back("transfer function " + source + ": its points span " + number(first) + ".." + number(last) +
                         ", so its " + std::to_string(entries) + " table entries would lie " + number(step) +
                         " values apart; sampled over the volume's values " + number(lo) + ".." + number(hi) +
                         " instead");
        t = bake_window(points, float(lo), float(hi), entries);
    }
    if (too_coarse(points, t, value_lo, value_hi, &step, &width, &at))
        notes->push_back("transfer function " + source + ": its table entries lie " + number(step) +
                         " values apart, so its change at " + number(at) + " (" + number(width) +
                         " wide) is smoothed over about " + number(2.0 * step) +
                         " values (the engine's table holds at most " + std::to_string(entries) + " entries)");
    return t;
}

hso_transfer_function_desc TransferTable::desc() const {
    hso_transfer_function_desc d{};
    d.rgba = rgba.data();
    d.entry_count = uint32_t(rgba.size() / 4);
    d.window_lo = lo;
    d.window_hi = hi;
    return d;
}

}  // namespace hso_tools
