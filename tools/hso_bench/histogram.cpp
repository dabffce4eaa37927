#include "histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace hso_bench {
namespace {

// Every voxel as a value (uint8, uint16 and int16 all fit in int32).
std::vector<int32_t> values_of(const hso_tools::VolumeFile &v) {
    const uint64_t n = v.voxel_count();
    std::vector<int32_t> out(n);
    const unsigned char *bytes = static_cast<const unsigned char *>(v.voxels());
    for (uint64_t i = 0; i < n; ++i) {
        if (v.type == HSO_VOXEL_UINT8) out[i] = bytes[i];
        else if (v.type == HSO_VOXEL_INT16) out[i] = reinterpret_cast<const int16_t *>(bytes)[i];
        else out[i] = reinterpret_cast<const uint16_t *>(bytes)[i];
    }
    return out;
}

std::string format(const char *fmt, double a, double b = 0, double c = 0, double d = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
    return buf;
}

}  // namespace

std::string histogram_summary(const hso_tools::VolumeFile &volume) {
    const std::vector<int32_t> values = values_of(volume);
    int32_t lo = values[0], hi = values[0];
    for (int32_t v : values) {
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
    }
    // Counts per value, then percentiles from the cumulative counts.
    std::vector<uint64_t> count(size_t(hi - lo) + 1, 0);
    for (int32_t v : values) ++count[size_t(v - lo)];
    const double n = double(values.size());
    auto percentile = [&](double p) {
        uint64_t seen = 0;
        for (size_t i = 0; i < count.size(); ++i) {
            seen += count[i];
            if (double(seen) >= p * n) return double(lo) + double(i);
        }
        return double(hi);
    };
    std::string out = volume.name + format(": %.0f voxels, values %.0f .. %.0f\n", n, lo, hi);
    out += format("  percentiles: p10 %.0f  p50 %.0f  p90 %.0f  p99 %.0f\n", percentile(0.10),
                  percentile(0.50), percentile(0.90), percentile(0.99));

    // 32 bins over [lo, hi]: log-scale bars and the fraction of voxels at or above each bin.
    const int kBins = 32;
    const double width = double(hi - lo + 1) / kBins;
    std::vector<uint64_t> bins(kBins, 0);
    for (size_t i = 0; i < count.size(); ++i) bins[std::min<size_t>(size_t(double(i) / width), kBins - 1)] += count[i];
    const double top = std::log10(double(*std::max_element(bins.begin(), bins.end())) + 1.0);
    uint64_t above = uint64_t(n);
    for (int b = 0; b < kBins; ++b) {
        const int bar = int(std::lround(40.0 * std::log10(double(bins[size_t(b)]) + 1.0) / top));
        out += format("  %6.0f .. %6.0f  >= %-9.3g ", lo + b * width, lo + (b + 1) * width - 1, double(above) / n);
        out += std::string(size_t(bar), '#') + "\n";
        above -= bins[size_t(b)];
    }

    // Valley: smooth the log histogram over 64 bins, find the background peak (the mode) and
    // the largest later local peak, and report the lowest point between them.
    const int kFine = 64;
    const double fine_width = double(hi - lo + 1) / kFine;
    std::vector<double> fine(kFine, 0.0), smooth(kFine, 0.0);
    for (size_t i = 0; i < count.size(); ++i) fine[std::min<size_t>(size_t(double(i) / fine_width), kFine - 1)] += double(count[i]);
    for (int b = 0; b < kFine; ++b) {
        double s = 0;
        int m = 0;
        for (int j = b - 2; j <= b + 2; ++j)
            if (j >= 0 && j < kFine) s += std::log10(fine[size_t(j)] + 1.0), ++m;
        smooth[size_t(b)] = s / m;
    }
    int mode = 0;
    for (int b = 1; b < kFine; ++b) mode = smooth[size_t(b)] > smooth[size_t(mode)] ? b : mode;
    int peak = -1;
    for (int b = mode + 2; b < kFine - 1; ++b)
        if (smooth[size_t(b)] >= smooth[size_t(b - 1)] && smooth[size_t(b)] >= smooth[size_t(b + 1)] &&
            (peak < 0 || smooth[size_t(b)] > smooth[size_t(peak)]))
            peak = b;
    if (peak > mode + 1) {
        int valley = mode + 1;
        for (int b = mode + 1; b < peak; ++b) valley = smooth[size_t(b)] < smooth[size_t(valley)] ? b : valley;
        out += format("  background peak near %.0f, next peak near %.0f, valley near %.0f\n",
                      lo + (mode + 0.5) * fine_width, lo + (peak + 0.5) * fine_width, lo + (valley + 0.5) * fine_width);
    } else {
        out += format("  background peak near %.0f, no later peak\n", lo + (mode + 0.5) * fine_width);
    }
    return out;
}

}  // namespace hso_bench
