#include "slice_panes.h"

#include <cmath>
#include <cstring>

namespace hso_view {

using hso_tools::VolumeFile;

namespace {

// For each world axis (x, y, z), the index axis that runs most nearly along it, and whether it
// runs that way (+1) or against it (-1): the assignment of index axes to world axes (one
// each) with the largest total alignment, so an oblique file still gets three distinct panes.
void world_axes(const VolumeFile &v, int index_of[3], int sign_of[3]) {
    static const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const auto &d = v.orientation.direction;  // column a: where index axis a points
    double best = -1;
    for (const auto &p : permutations) {
        double sum = 0;
        for (int w = 0; w < 3; ++w) sum += std::fabs(d[w][p[w]]);
        if (sum > best) {
            best = sum;
            for (int w = 0; w < 3; ++w) index_of[w] = p[w], sign_of[w] = d[w][p[w]] < 0 ? -1 : 1;
        }
    }
}

}  // namespace

std::array<SlicePane, 3> slice_panes(const VolumeFile &v) {
    int index_of[3], sign_of[3];
    world_axes(v, index_of, sign_of);
    const bool patient = v.orientation.given;
    // What lies towards +world axis w and towards -w.
    const char *towards[3][2] = {{"L", "R"}, {"P", "A"}, {"S", "I"}};
    const char *index_towards[3][2] = {{"+x", "-x"}, {"+y", "-y"}, {"+z", "-z"}};
    struct Layout {
        const char *name, *plain_name;
        int normal, across, down;      // world axes
        int across_sign, down_sign;    // the world direction that runs right / downwards
    };
    // Radiological reading: axial from the feet, anterior up; coronal from the front;
    // sagittal from the patient's left (anterior on the left); head up in both.
    static const Layout layouts[3] = {{"axial", "xy", 2, 0, 1, +1, +1},
                                      {"coronal", "xz", 1, 0, 2, +1, -1},
                                      {"sagittal", "yz", 0, 1, 2, +1, -1}};
    std::array<SlicePane, 3> panes;
    for (int i = 0; i < 3; ++i) {
        const Layout &l = layouts[i];
        SlicePane &p = panes[size_t(i)];
        p.name = patient ? l.name : l.plain_name;
        p.normal = index_of[l.normal];
        p.across = index_of[l.across];
        p.down = index_of[l.down];
        p.across_flip = sign_of[l.across] * l.across_sign < 0;
        p.down_flip = sign_of[l.down] * l.down_sign < 0;
        // Letters name world directions for a patient frame, index directions otherwise.
        auto letter = [&](int world_axis, int world_sign) -> std::string {
            if (patient) return towards[world_axis][world_sign > 0 ? 0 : 1];
            const int index_sign = world_sign * sign_of[world_axis];  // +1 always without a frame
            return index_towards[index_of[world_axis]][index_sign > 0 ? 0 : 1];
        };
        p.right = letter(l.across, l.across_sign);
        p.left = letter(l.across, -l.across_sign);
        p.bottom = letter(l.down, l.down_sign);
        p.top = letter(l.down, -l.down_sign);
    }
    return panes;
}

double voxel_value(const VolumeFile &v, uint32_t x, uint32_t y, uint32_t z) {
    const size_t i = x + size_t(v.dims[0]) * (y + size_t(v.dims[1]) * z);
    const unsigned char *bytes = static_cast<const unsigned char *>(v.voxels());
    switch (v.type) {
        case HSO_VOXEL_UINT8: return bytes[i];
        case HSO_VOXEL_UINT16: return v.storage[i];
        case HSO_VOXEL_INT16: {
            int16_t s;
            std::memcpy(&s, bytes + 2 * i, 2);
            return s;
        }
        default: {
            float f;
            std::memcpy(&f, bytes + 4 * i, 4);
            return f;
        }
    }
}

std::vector<uint32_t> slice_pixels(const VolumeFile &v, const SlicePane &p, uint32_t index, const SliceLook &look) {
    const uint32_t width = v.dims[p.across], height = v.dims[p.down];
    std::vector<uint32_t> pixels(size_t(width) * height);
    const double span = look.hi - look.lo;
    const size_t entries = look.labels ? look.labels->rgba.size() / 4 : 0;
    uint32_t at[3];
    at[p.normal] = index;
    for (uint32_t row = 0; row < height; ++row) {
        at[p.down] = p.down_flip ? height - 1 - row : row;
        for (uint32_t col = 0; col < width; ++col) {
            at[p.across] = p.across_flip ? width - 1 - col : col;
            const double value = voxel_value(v, at[0], at[1], at[2]);
            uint32_t r = 0, g = 0, b = 0;
            if (look.labels) {
                // The engine's rule: the nearest label, and unlisted or invisible ones are not drawn.
                const double label = std::nearbyint(value);
                if (label >= 0 && label < double(entries)) {
                    const float *c = &look.labels->rgba[4 * size_t(label)];
                    if (c[3] > 0) {
                        r = uint32_t(std::lround(c[0] * 255.0f));
                        g = uint32_t(std::lround(c[1] * 255.0f));
                        b = uint32_t(std::lround(c[2] * 255.0f));
                    }
                }
            } else {
                const double t = span > 0 ? (value - look.lo) / span : (value >= look.lo ? 1.0 : 0.0);
                r = g = b = uint32_t(std::lround(255.0 * std::fmin(1.0, std::fmax(0.0, t))));  // NaN: black
            }
            pixels[size_t(row) * width + col] = r | g << 8 | b << 16 | 0xffu << 24;
        }
    }
    return pixels;
}

void voxel_world(const VolumeFile &v, const double voxel[3], double world[3]) {
    double local[3];
    for (int a = 0; a < 3; ++a) local[a] = voxel[a] * v.spacing[a];
    for (int r = 0; r < 3; ++r) {
        if (!v.orientation.given) {
            world[r] = local[r];
            continue;
        }
        world[r] = v.orientation.origin[r];
        for (int a = 0; a < 3; ++a) world[r] += v.orientation.direction[r][a] * local[a];
    }
}

}  // namespace hso_view
