// hso-diff: how far apart two images are (RMSE, PSNR, largest error, differing pixels), and
// where, as a heat map. Both images are read through OpenImageIO as floats in [0, 1] per
// channel (8-bit values v become v / 255), so a PNG and an EXR of one render compare fairly.
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/core/cli.h"
#include "common/core/json_writer.h"
#include "common/core/tool_error.h"
#include "common/oiio/image_claim.h"
#include "common/oiio/image_file.h"

using namespace hso_tools;

namespace {

const char *kUsage = R"(usage: hso-diff A B [options]

Compares images A and B (same size and channel count) channel by channel.

  --heatmap OUT.png   write the per-pixel largest channel error as a heat map (black = equal,
                      then red, yellow, white at --scale)
  --scale E           error shown as white in the heat map (default: the largest error)
  --max-error E       exit with status 1 if the largest error exceeds E (default: never)
  --json              print JSON instead of text
)";

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;
};

Image read_image(const std::string &path) {
    // The claimed size is checked against the file and kMaxImageValues before the allocation.
    auto in = open_image_checked(path);
    const OIIO::ImageSpec &spec = in->spec();
    Image im;
    im.width = spec.width;
    im.height = spec.height;
    im.channels = spec.nchannels;
    im.pixels.resize(size_t(im.width) * size_t(im.height) * size_t(im.channels));
    if (!in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data()))
        throw ToolError(path + ": cannot decode the image (" + in->geterror() + ")");
    return im;
}

// Black -> red -> yellow -> white as t goes 0 -> 1.
void heat_colour(double t, unsigned char rgba[4]) {
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double r = std::min(1.0, 3 * t), g = std::min(1.0, std::max(0.0, 3 * t - 1)),
                 b = std::min(1.0, std::max(0.0, 3 * t - 2));
    rgba[0] = (unsigned char)std::lround(255 * r);
    rgba[1] = (unsigned char)std::lround(255 * g);
    rgba[2] = (unsigned char)std::lround(255 * b);
    rgba[3] = 255;
}

int run(int argc, char **argv) {
    std::string a_path, b_path, heatmap;
    double scale = 0, max_error = -1;
    bool json = false;
    ArgReader r(argc, argv);
    std::string arg;
    while (r.next(&arg)) {
        if (arg == "-h" || arg == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (arg == "--heatmap") heatmap = r.value(arg);
        else if (arg == "--scale") scale = r.number(arg, 1e-9, 1e9);
        else if (arg == "--max-error") max_error = r.number(arg, 0, 1e9);
        else if (arg == "--json") json = true;
        else if (!arg.empty() && arg[0] == '-') throw UsageError("unknown option '" + arg + "' (see --help)");
        else if (a_path.empty()) a_path = arg;
        else if (b_path.empty()) b_path = arg;
        else throw UsageError("more than two images given (see --help)");
    }
    if (b_path.empty()) throw UsageError("give two images to compare (see --help)");
    if (!heatmap.empty()) check_image_path(heatmap);

    const Image a = read_image(a_path), b = read_image(b_path);
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        throw ToolError(a_path + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + "x" +
                        std::to_string(a.channels) + " but " + b_path + " is " + std::to_string(b.width) + "x" +
                        std::to_string(b.height) + "x" + std::to_string(b.channels));
    // The heat map's format, now that its size is known, before any work on the pixels.
    if (!heatmap.empty()) check_image_outputs({heatmap}, uint32_t(a.width), uint32_t(a.height), false);
    const size_t pixels = size_t(a.width) * size_t(a.height), c = size_t(a.channels);
    std::vector<float> worst(pixels, 0.0f);
    double sum2 = 0, largest = 0;
    uint64_t differing = 0;
    for (size_t p = 0; p < pixels; ++p) {
        for (size_t k = 0; k < c; ++k) {
            const double d = std::fabs(double(a.pixels[p * c + k]) - double(b.pixels[p * c + k]));
            sum2 += d * d;
            if (d > worst[p]) worst[p] = float(d);
        }
        if (worst[p] > 0) ++differing;
        if (worst[p] > largest) largest = worst[p];
    }
    const double rmse = std::sqrt(sum2 / double(pixels * c));
    const double psnr = rmse > 0 ? 20.0 * std::log10(1.0 / rmse) : INFINITY;

    if (!heatmap.empty()) {
        const double white = scale > 0 ? scale : (largest > 0 ? largest : 1.0);
        std::vector<unsigned char> rgba(pixels * 4);
        for (size_t p = 0; p < pixels; ++p) heat_colour(worst[p] / white, &rgba[p * 4]);
        write_image(heatmap, uint32_t(a.width), uint32_t(a.height), rgba.data(), false);
    }
    if (json) {
        JsonWriter j;
        j.begin_object().value("a", a_path).value("b", b_path).value("width", a.width).value("height", a.height)
            .value("channels", a.channels).value("rmse", rmse).value("psnr_db", std::isfinite(psnr) ? psnr : 1e300)
            .value("identical", rmse == 0).value("max_error", largest).value("differing_pixels", differing)
            .value("heatmap", heatmap).end_object();
        std::printf("%s\n", j.str().c_str());
    } else {
        std::printf("%dx%d, %d channels: RMSE %.6g, PSNR %s dB, max error %.6g (%.1f/255), %llu of %zu pixels differ\n",
                    a.width, a.height, a.channels, rmse,
                    std::isfinite(psnr) ? std::to_string(psnr).c_str() : "inf", largest, largest * 255.0,
                    static_cast<unsigned long long>(differing), pixels);
    }
    return max_error >= 0 && largest > max_error ? 1 : 0;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-diff", run, argc, argv); }
