// Line plots as PNG, drawn into a pixel buffer and written through OpenImageIO, with text
// from OpenImageIO's render_text when it has a font (without one the plot has no labels and
// the report says so; the tables carry the same numbers).
#pragma once

#include <string>
#include <vector>

namespace hso_bench {

struct Series {
    std::string name;
    std::vector<double> x, y;
    std::vector<std::string> labels;   // per point, may be empty
};

struct PlotSpec {
    std::string title, x_label, y_label;
    bool log_x = true, log_y = true;
};

// Writes the plot. Returns "" on success, else what went wrong (the caller reports it and
// carries on: plots are a convenience, the numbers are in the tables). Points that are not
// finite (or not positive on a log axis) are left out.
std::string write_plot(const std::string &path, const PlotSpec &spec, const std::vector<Series> &series);

}  // namespace hso_bench
