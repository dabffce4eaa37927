#include "plot.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/core/tool_error.h"
#include "common/oiio/image_file.h"

namespace hso_bench {
namespace {

constexpr int kWidth = 960, kHeight = 600;
constexpr int kLeft = 90, kRight = 230, kTop = 70, kBottom = 70;   // plot area margins

struct Rgb {
    float r, g, b;
};

// Distinct colours, in the order the benchmark lists its methods.
const Rgb kPalette[] = {{0.55f, 0.55f, 0.55f}, {0.45f, 0.65f, 0.95f}, {0.05f, 0.25f, 0.75f},
                        {1.00f, 0.65f, 0.30f}, {0.85f, 0.20f, 0.05f}, {0.10f, 0.60f, 0.20f},
                        {0.00f, 0.00f, 0.00f}, {0.60f, 0.20f, 0.70f}};

class Canvas {
   public:
    Canvas() : px_(size_t(kWidth) * kHeight * 3, 1.0f) {}
    void dot(int x, int y, Rgb c) {
        if (x < 0 || y < 0 || x >= kWidth || y >= kHeight) return;
        float *p = &px_[(size_t(y) * kWidth + x) * 3];
        p[0] = c.r, p[1] = c.g, p[2] = c.b;
    }
    void square(int x, int y, int half, Rgb c) {
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) dot(x + dx, y + dy, c);
    }
    void line(double x0, double y0, double x1, double y1, int half, Rgb c) {
        const double steps = std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
        for (double i = 0; i <= steps; ++i) {
            const double t = i / steps;
            square(int(std::lround(x0 + t * (x1 - x0))), int(std::lround(y0 + t * (y1 - y0))), half, c);
        }
    }
    std::vector<float> &pixels() { return px_; }

   private:
    std::vector<float> px_;
};

struct Axis {
    bool log;
    double lo, hi;   // in plotted units (log10 of the value on a log axis)
    int from, to;    // pixel range
    double map(double v) const {
        const double u = log ? std::log10(v) : v;
        return from + (u - lo) / (hi - lo) * (to - from);
    }
};

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

Axis make_axis(const std::vector<Series> &series, bool x, bool log, int from, int to) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Series &s : series)
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            const double v = x ? s.x[i] : s.y[i], other = x ? s.y[i] : s.x[i];
            if (!usable(v, log) || !std::isfinite(other)) continue;
            const double u = log ? std::log10(v) : v;
            lo = std::min(lo, u);
            hi = std::max(hi, u);
        }
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
    const double pad = 0.06 * (hi - lo);
    return Axis{log, lo - pad, hi + pad, from, to};
}

// Tick values: 1-2-5 steps on a linear axis; decades on a log axis (with 2 and 5 between
// them when the axis spans less than three decades).
std::vector<double> ticks(const Axis &a) {
    std::vector<double> t;
    if (a.log) {
        const bool fine = a.hi - a.lo < 3;
        for (int e = int(std::floor(a.lo)); e <= int(std::ceil(a.hi)); ++e)
            for (double m : {1.0, 2.0, 5.0}) {
                if (!fine && m != 1.0) continue;
                const double v = m * std::pow(10.0, e);
                if (std::log10(v) >= a.lo && std::log10(v) <= a.hi) t.push_back(v);
            }
        return t;
    }
    const double raw = (a.hi - a.lo) / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 2 ? 2 * mag : (raw / mag < 5 ? 5 * mag : 10 * mag);
    for (double v = std::ceil(a.lo / step) * step; v <= a.hi; v += step) t.push_back(v);
    return t;
}

std::string tick_text(double v) {
    char buf[32];
    if (v != 0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)) std::snprintf(buf, sizeof buf, "%.0e", v);
    else std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

std::string write_plot(const std::string &path, const PlotSpec &spec, const std::vector<Series> &series) {
    Canvas canvas;
    const Axis ax = make_axis(series, true, spec.log_x, kLeft, kWidth - kRight);
    const Axis ay = make_axis(series, false, spec.log_y, kHeight - kBottom, kTop);
    const Rgb grid{0.88f, 0.88f, 0.88f}, black{0, 0, 0};
    const std::vector<double> xt = ticks(ax), yt = ticks(ay);
    for (double v : xt) canvas.line(ax.map(v), kTop, ax.map(v), kHeight - kBottom, 0, grid);
    for (double v : yt) canvas.line(kLeft, ay.map(v), kWidth - kRight, ay.map(v), 0, grid);
    canvas.line(kLeft, kHeight - kBottom, kWidth - kRight, kHeight - kBottom, 0, black);
    canvas.line(kLeft, kTop, kLeft, kHeight - kBottom, 0, black);
    for (size_t s = 0; s < series.size(); ++s) {
        const Rgb c = kPalette[s % (sizeof kPalette / sizeof kPalette[0])];
        const Series &se = series[s];
        bool have_prev = false;
        double px = 0, py = 0;
        for (size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
            if (!usable(se.x[i], spec.log_x) || !usable(se.y[i], spec.log_y)) continue;
            const double x = ax.map(se.x[i]), y = ay.map(se.y[i]);
            if (have_prev) canvas.line(px, py, x, y, 1, c);
            canvas.square(int(std::lround(x)), int(std::lround(y)), 3, c);
            px = x, py = y, have_prev = true;
        }
    }

    OIIO::ImageBuf buf(OIIO::ImageSpec(kWidth, kHeight, 3, OIIO::TypeDesc::FLOAT), canvas.pixels().data());
    OIIO::ImageBuf image;
    image.copy(buf);   // own the pixels: render_text writes into them
    bool text_ok = true;
    const float ink[3] = {0, 0, 0};
    auto text = [&](int x, int y, const std::string &s, int size, OIIO::ImageBufAlgo::TextAlignX align,
                    const float *colour) {
        if (text_ok && !s.empty())
            text_ok = OIIO::ImageBufAlgo::render_text(image, x, y, s, size, "DejaVuSans",
                                                      OIIO::cspan<float>(colour, 3), align);
    };
    using TA = OIIO::ImageBufAlgo::TextAlignX;
    text(kLeft, 28, spec.title, 20, TA::Left, ink);
    for (double v : xt) text(int(ax.map(v)), kHeight - kBottom + 22, tick_text(v), 14, TA::Center, ink);
    for (double v : yt) text(kLeft - 8, int(ay.map(v)) + 5, tick_text(v), 14, TA::Right, ink);
    text((kLeft + kWidth - kRight) / 2, kHeight - 18, spec.x_label, 16, TA::Center, ink);
    text(12, kTop - 14, spec.y_label, 16, TA::Left, ink);
    for (size_t s = 0; s < series.size(); ++s) {
        const Rgb c = kPalette[s % (sizeof kPalette / sizeof kPalette[0])];
        const float colour[3] = {c.r, c.g, c.b};
        const int y = kTop + 20 + int(s) * 24;
        text(kWidth - kRight + 40, y + 5, series[s].name, 15, TA::Left, ink);
        // The legend swatch: drawn straight into the image (the canvas is already copied).
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = 0; dx < 26; ++dx) image.setpixel(kWidth - kRight + 10 + dx, y + dy, colour, 3);
        // Point labels once, on the first series (the methods share the error axis).
        if (s == 0)
            for (size_t i = 0; i < series[s].labels.size() && i < series[s].x.size(); ++i)
                if (usable(series[s].x[i], spec.log_x) && usable(series[s].y[i], spec.log_y))
                    text(int(ax.map(series[s].x[i])) + 6, int(ay.map(series[s].y[i])) - 8, series[s].labels[i], 13,
                         TA::Left, ink);
    }
    // Through image_file, like every image the tools write: all or nothing.
    std::vector<unsigned char> rgb(size_t(kWidth) * kHeight * 3);
    if (!image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, rgb.data())) return path + ": " + image.geterror();
    try {
        hso_tools::write_image(path, uint32_t(kWidth), uint32_t(kHeight), rgb.data(), false, 3);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return text_ok ? "" : path + ": written without text (OpenImageIO has no usable font)";
}

}  // namespace hso_bench
