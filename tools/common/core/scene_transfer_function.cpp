#include "common/core/scene_transfer_function.h"

#include <cstdio>

#include "common/core/colormaps.h"
#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

std::string range_text(double lo, double hi) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%g .. %g", lo, hi);
    return buf;
}

}  // namespace

void check_transfer_choice(const TransferChoice &c) {
    if (!c.colormap.empty() && !is_colormap(c.colormap)) {
        std::string names;
        for (const std::string &n : colormap_names()) names += (names.empty() ? "" : "|") + n;
        throw UsageError("--colormap: '" + c.colormap + "' is not one of " + names);
    }
    if (!c.colormap.empty() && (!c.tf.empty() || c.opaque))
        throw UsageError(std::string("--colormap makes the transfer function; it takes no ") +
                         (c.opaque ? "--opaque" : "--tf"));
}

SceneTransfer::SceneTransfer(const TransferChoice &choice, const DatasetInfo *known) : choice_(choice) {
    check_transfer_choice(choice);
    const bool colormap = !choice.colormap.empty() || (choice.tf.empty() && !choice.opaque &&
                                                       (choice.has_window || choice.mode != HSO_MODE_COMPOSITE));
    if (colormap) return;
    name_ = !choice.tf.empty() ? choice.tf : known ? (choice.opaque ? known->opaque : known->translucent) : "ramp";
    loaded_ = load_transfer_function(name_);
}

std::vector<ControlPoint> SceneTransfer::points(double value_lo, double value_hi, std::string *description,
                                                std::vector<std::string> *notes) const {
    const double lo = choice_.has_window ? choice_.level - 0.5 * choice_.window : value_lo;
    const double hi = choice_.has_window ? choice_.level + 0.5 * choice_.window : value_hi;
    const std::string window = choice_.has_window ? "the window " + range_text(lo, hi)
                                                  : "the data's values " + range_text(lo, hi);
    std::string what;
    std::vector<ControlPoint> points;
    if (!name_.empty()) {
        what = (find_preset(name_) ? "preset " : "") + name_;
        points = loaded_;
        const double first = points.front().scalar, last = points.back().scalar;
        if (choice_.has_window) {
            // The span onto the window; a function of one scalar keeps its place at the level.
            for (ControlPoint &p : points)
                p.scalar = last > first ? lo + (p.scalar - first) * (hi - lo) / (last - first) : choice_.level;
            what += " moved onto " + window;
        }
    } else {
        const std::string name = choice_.colormap.empty() ? "grey" : choice_.colormap;
        const bool projection = choice_.mode != HSO_MODE_COMPOSITE;
        // A window of no width (a constant volume) still needs increasing scalars.
        const double top = hi > lo ? hi : lo + 1.0;
        for (const auto &s : colormap_samples(name))
            points.push_back({lo + s[0] * (top - lo),
                              {float(s[1]), float(s[2]), float(s[3]), float(projection ? 1.0 : kRampOpacity * s[0])}});
        char rising[64];
        std::snprintf(rising, sizeof rising, ", opacity rising to %g", kRampOpacity);
        what = "colormap " + name + " over " + window + (projection ? ", opaque" : rising);
    }
    if (description) *description = what;
    if (notes && (name_.empty() || choice_.has_window)) notes->push_back("transfer function: " + what);
    return points;
}

TransferTable SceneTransfer::table(double value_lo, double value_hi, std::vector<std::string> *notes,
                                   std::string *description) const {
    const std::vector<ControlPoint> fitted = points(value_lo, value_hi, description, notes);
    return fit_transfer_function(fitted, value_lo, value_hi, source(), notes);
}

}  // namespace hso_tools
