#include "resample.h"

#include <cmath>
#include <thread>
#include <type_traits>
#include <vector>

namespace hso_bench {
namespace {

struct Axis {
    std::vector<uint32_t> i0, i1;
    std::vector<float> f;
};

// Per new index: the two old voxels and the weight of the second.
Axis axis_map(uint32_t old_dim, uint32_t factor) {
    Axis a;
    const uint32_t n = old_dim * factor;
    a.i0.resize(n);
    a.i1.resize(n);
    a.f.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        double x = (i + 0.5) / factor - 0.5;
        x = x < 0 ? 0 : (x > old_dim - 1 ? old_dim - 1 : x);
        const uint32_t c = uint32_t(std::floor(x));
        a.i0[i] = c;
        a.i1[i] = c + 1 < old_dim ? c + 1 : c;
        a.f[i] = float(x - c);
    }
    return a;
}

template <class T>
void resample_slices(const T *in, T *out, const uint32_t od[3], const uint32_t nd[3], const Axis ax[3],
                     uint32_t z_begin, uint32_t z_end) {
    auto at = [&](uint32_t x, uint32_t y, uint32_t z) {
        return float(in[x + size_t(od[0]) * (y + size_t(od[1]) * z)]);
    };
    const double lo = std::is_signed<T>::value ? -32768.0 : 0.0;
    const double hi = sizeof(T) == 1 ? 255.0 : (std::is_signed<T>::value ? 32767.0 : 65535.0);
    for (uint32_t z = z_begin; z < z_end; ++z)
        for (uint32_t y = 0; y < nd[1]; ++y)
            for (uint32_t x = 0; x < nd[0]; ++x) {
                const uint32_t x0 = ax[0].i0[x], x1 = ax[0].i1[x], y0 = ax[1].i0[y], y1 = ax[1].i1[y];
                const uint32_t z0 = ax[2].i0[z], z1 = ax[2].i1[z];
                const float fx = ax[0].f[x], fy = ax[1].f[y], fz = ax[2].f[z];
                auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
                const float a = lerp(at(x0, y0, z0), at(x1, y0, z0), fx), b = lerp(at(x0, y1, z0), at(x1, y1, z0), fx);
                const float c = lerp(at(x0, y0, z1), at(x1, y0, z1), fx), d = lerp(at(x0, y1, z1), at(x1, y1, z1), fx);
                double v = std::round(double(lerp(lerp(a, b, fy), lerp(c, d, fy), fz)));
                v = v < lo ? lo : (v > hi ? hi : v);
                out[x + size_t(nd[0]) * (y + size_t(nd[1]) * z)] = T(v);
            }
}

template <class T>
void resample_all(const T *in, T *out, const uint32_t od[3], const uint32_t nd[3], const Axis ax[3]) {
    // Two threads over z: the machine this is meant for has two cores.
    const uint32_t half = nd[2] / 2;
    std::thread helper([&] { resample_slices(in, out, od, nd, ax, half, nd[2]); });
    resample_slices(in, out, od, nd, ax, 0, half);
    helper.join();
}

}  // namespace

hso_tools::VolumeFile upsample(const hso_tools::VolumeFile &v, uint32_t factor) {
    hso_tools::VolumeFile out;
    out.path = v.path;
    out.name = v.name;
    out.type = v.type;
    for (int a = 0; a < 3; ++a) {
        out.dims[a] = v.dims[a] * factor;
        out.spacing[a] = v.spacing[a] / float(factor);
    }
    const Axis ax[3] = {axis_map(v.dims[0], factor), axis_map(v.dims[1], factor), axis_map(v.dims[2], factor)};
    out.storage.assign((out.voxel_count() * out.voxel_bytes() + 1) / 2, 0);
    const void *in = v.voxels();
    void *dst = out.storage.data();
    if (v.type == HSO_VOXEL_UINT8)
        resample_all(static_cast<const uint8_t *>(in), static_cast<uint8_t *>(dst), v.dims, out.dims, ax);
    else if (v.type == HSO_VOXEL_INT16)
        resample_all(static_cast<const int16_t *>(in), static_cast<int16_t *>(dst), v.dims, out.dims, ax);
    else
        resample_all(static_cast<const uint16_t *>(in), static_cast<uint16_t *>(dst), v.dims, out.dims, ax);
    return out;
}

}  // namespace hso_bench
