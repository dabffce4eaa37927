// libFuzzer target: random volumes, transfer functions and render descs on small volumes, with
// HSO_ACCEL_NONE as the oracle.
//
// The input builds (through FuzzedDataProvider) a volume of 1..20 voxels a side (uint8, uint16
// or int16; noise, sparse points, a ball, a checkerboard, constant, or the input's own bytes),
// spacings, an orientation for a third (a signed axis permutation or a rotation, about an
// origin), a brick of a larger volume for a quarter, octree levels, a transfer function (1..256 entries, opacities among 0, 1e-6, 1 and
// arbitrary; windows possibly narrower than one value), and a render desc whose camera fields
// are drawn from the values that break ray casters (+-0, denormals, 1e-12, 1e-7 off a face,
// octant faces, the box's faces, 1e6 .. 3e38, NaN, infinities) or are raw float bits, with or
// without the per-pixel lattice jitter, pre-integrated or not. Then:
//   - every accelerator x leap x resume returns the same status as HSO_ACCEL_NONE;
//   - on success: the same RGBA32F image bit for bit, every value finite in [0, 1], the same
//     rays / hits / lattice points, samples + skipped = lattice points, and the work bounds of
//     tests/engine/hard_cases/hard_case_check.h (lattice points per ray <= box chord / step + 2, node
//     visits <= 3 * levels * (lattice points + HSO_LONG_RUN_POINTS * terminated rays), distance-map
//     lookups <= lattice points + (HSO_LONG_RUN_POINTS - 1) * terminated rays, 0 <= shifts down - up
//     <= hits * (levels - 1)). A terminated ray's lattice_points end at its terminating point,
//     but its traversal has looked up to HSO_LONG_RUN_POINTS positions further: a run is handed to
//     the integrator once its end is found (docs/DESIGN.md, "Runs").
//   - on failure: the image untouched and the stats zeroed.
// A violation prints what differed and aborts (libFuzzer saves the input). Run on that input with
// HSO_FUZZ_DUMP=DIR, the target also prints the case and writes its voxels and table (dump_case).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace {

[[noreturn]] void finding(const std::string &what) {
    std::fprintf(stderr, "fuzz_render: %s\n", what.c_str());
    std::abort();
}

float special_or_raw(FuzzedDataProvider &in, float scale) {
    static const float specials[] = {0.0f,   -0.0f,  1e-40f, -1e-40f, 1e-12f, -1e-12f, 1e-7f,  -1e-7f,
                                     0.5f,   -0.5f,  1.0f,   2.0f,    4.0f,   8.0f,    16.0f,  32.0f,
                                     -1.0f,  1e6f,   -1e6f,  1e12f,   1e20f,  -1e30f,  3e38f,  -3e38f,
                                     std::numeric_limits<float>::quiet_NaN(), INFINITY, -INFINITY, 64.0f};
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
        case 0: return specials[in.ConsumeIntegralInRange<size_t>(0, sizeof specials / sizeof specials[0] - 1)];
        case 1: {  // near a multiple of 1/4 (octant faces, voxel centres, the box's faces at -0.5)
            const float q = float(in.ConsumeIntegralInRange<int>(-8, 96)) * 0.25f;
            return q + (in.ConsumeBool() ? 0.0f : float(in.ConsumeIntegralInRange<int>(-3, 3)) * 1e-7f * scale);
        }
        case 2: return in.ConsumeFloatingPointInRange<float>(-2.0f * scale, 3.0f * scale);
        default: {
            const uint32_t bits = in.ConsumeIntegral<uint32_t>();
            float f;
            std::memcpy(&f, &bits, sizeof f);
            return f;
        }
    }
}

// HSO_FUZZ_DUMP=DIR, run on one input (`fuzz_render INPUT`): the case on stderr, and its voxels
// (DIR/voxels.raw, native byte order, x fastest) and its table (DIR/transfer_function.raw, RGBA
// floats) as files, so that a finding can be rebuilt against the public API alone (as
// ROBUSTNESS.md's item 22 was).
void dump_case(const char *dir, const hso_engine_desc &d, const hso_transfer_function_desc &tf,
               const hso_render_desc &rd, uint32_t width, uint32_t height, size_t voxel_bytes) {
    const hso_volume_desc &v = d.volume;
    const hso_camera &c = rd.camera;
    std::fprintf(stderr, "volume: dims %u %u %u, type %d, spacing %.9g %.9g %.9g, levels %u, preintegration %u\n",
                 v.dims[0], v.dims[1], v.dims[2], int(v.type), v.spacing[0], v.spacing[1], v.spacing[2], d.octree_levels,
                 d.preintegration);
    std::fprintf(stderr, "  direction %.9g %.9g %.9g / %.9g %.9g %.9g / %.9g %.9g %.9g, origin %.9g %.9g %.9g\n",
                 v.direction[0], v.direction[1], v.direction[2], v.direction[3], v.direction[4], v.direction[5],
                 v.direction[6], v.direction[7], v.direction[8], v.origin[0], v.origin[1], v.origin[2]);
    std::fprintf(stderr, "  brick: global %u %u %u, offset %u %u %u, owned %u-%u %u-%u %u-%u\n", v.global_dims[0],
                 v.global_dims[1], v.global_dims[2], v.brick_offset[0], v.brick_offset[1], v.brick_offset[2],
                 v.owned_first[0], v.owned_end[0], v.owned_first[1], v.owned_end[1], v.owned_first[2], v.owned_end[2]);
    std::fprintf(stderr, "table: %u entries, window %.9g .. %.9g, labels %u\n", tf.entry_count, tf.window_lo,
                 tf.window_hi, tf.labels);
    std::fprintf(stderr, "camera: projection %u, position %.9g %.9g %.9g, target %.9g %.9g %.9g, up %.9g %.9g %.9g, "
                 "fov %.9g, view height %.9g\n", unsigned(c.projection), c.position[0], c.position[1], c.position[2],
                 c.target[0], c.target[1], c.target[2], c.up[0], c.up[1], c.up[2], c.fov_y_degrees, c.view_height);
    std::fprintf(stderr, "render: %ux%u, step %.9g, termination %.9g, shading %d, jitter %u, mode %u, preintegrate %u, "
                 "background %.9g %.9g %.9g %.9g\n", width, height, rd.step, rd.termination_opacity, int(rd.shading),
                 rd.jitter, unsigned(rd.mode), rd.preintegrate, rd.background[0], rd.background[1], rd.background[2],
                 rd.background[3]);
    std::fprintf(stderr, "  crop %u: %u-%u %u-%u %u-%u; %u clip planes\n", rd.crop, rd.crop_box[0], rd.crop_box[1],
                 rd.crop_box[2], rd.crop_box[3], rd.crop_box[4], rd.crop_box[5], rd.clip_plane_count);
    for (uint32_t i = 0; i < rd.clip_plane_count && i < HSO_MAX_CLIP_PLANES; ++i)
        std::fprintf(stderr, "  plane %.9g %.9g %.9g %.9g\n", rd.clip_planes[i][0], rd.clip_planes[i][1],
                     rd.clip_planes[i][2], rd.clip_planes[i][3]);
    const std::string base(dir);
    if (FILE *f = std::fopen((base + "/voxels.raw").c_str(), "wb")) {
        std::fwrite(v.voxels, 1, voxel_bytes, f);
        std::fclose(f);
    }
    if (FILE *f = std::fopen((base + "/transfer_function.raw").c_str(), "wb")) {
        std::fwrite(tf.rgba, sizeof(float), 4 * size_t(tf.entry_count), f);
        std::fclose(f);
    }
}

std::string variant_name(hso_accelerator a, hso_leap l, hso_resume r) {
    return "accelerator " + std::to_string(a) + " leap " + std::to_string(l) + " resume " + std::to_string(r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    FuzzedDataProvider in(data, size);

    // ---- the volume
    uint32_t dims[3];
    for (uint32_t &d : dims) d = in.ConsumeIntegralInRange<uint32_t>(1, 20);
    const hso_voxel_type types[4] = {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32};
    const hso_voxel_type type = types[in.ConsumeIntegralInRange<int>(0, 3)];
    const bool is_float = type == HSO_VOXEL_FLOAT32;
    const int32_t lo = type == HSO_VOXEL_INT16 || is_float ? -32768 : 0,
                  hi = type == HSO_VOXEL_UINT8 ? 255 : (type == HSO_VOXEL_UINT16 ? 65535 : 32767);
    // float32: the int16 pattern values times a scale (tiny to near FLT_MAX), and the pattern's
    // second value replaced by NaN, +inf or -inf in some inputs (hso.h, FLOAT VOXELS).
    static const float float_scales[] = {1.0f, 0.001f, 1e-30f, 1e34f, 1e-42f};
    const float value_scale = is_float ? float_scales[in.ConsumeIntegralInRange<int>(0, 4)] : 1.0f;
    static const float float_specials[] = {0.0f, NAN, INFINITY, -INFINITY};
    const int special = is_float ? in.ConsumeIntegralInRange<int>(0, 3) : 0;
    const size_t n = size_t(dims[0]) * dims[1] * dims[2];
    std::vector<uint16_t> storage(is_float ? 2 * n : n);
    const int pattern = in.ConsumeIntegralInRange<int>(0, 5);
    const int32_t a = in.ConsumeIntegralInRange<int32_t>(lo, hi), b = in.ConsumeIntegralInRange<int32_t>(lo, hi);
    const uint32_t seed = in.ConsumeIntegral<uint32_t>();
    for (uint32_t z = 0, i = 0; z < dims[2]; ++z)
        for (uint32_t y = 0; y < dims[1]; ++y)
            for (uint32_t x = 0; x < dims[0]; ++x, ++i) {
                uint32_t h = (x * 73856093u) ^ (y * 19349663u) ^ (z * 83492791u) ^ seed;
                h ^= h >> 13;
                h *= 0x5bd1e995u;
                h ^= h >> 15;
                int32_t v = a;
                switch (pattern) {
                    case 0: v = (h & 7) == 0 ? b : a; break;                                  // sparse
                    case 1: v = h % 64 == 0 ? b : a; break;                                   // salt
                    case 2: v = ((x + y + z) & 1) ? b : a; break;                             // checkerboard
                    case 3: {                                                                 // ball
                        const float cx = 0.5f * (dims[0] - 1), cy = 0.5f * (dims[1] - 1), cz = 0.5f * (dims[2] - 1);
                        const float r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz);
                        v = r2 < 0.2f * (cx * cx + cy * cy + cz * cz) + 0.3f ? b : a;
                        break;
                    }
                    case 4: v = a; break;                                                     // constant
                    default: v = lo + int32_t(in.ConsumeIntegral<uint16_t>() % uint32_t(hi - lo + 1)); break;
                }
                if (is_float) {
                    const float f = special && v == b ? float_specials[special] : float(v) * value_scale;
                    std::memcpy(reinterpret_cast<unsigned char *>(storage.data()) + 4 * size_t(i), &f, 4);
                } else if (type == HSO_VOXEL_UINT8) reinterpret_cast<uint8_t *>(storage.data())[i] = uint8_t(v);
                else if (type == HSO_VOXEL_INT16) reinterpret_cast<int16_t *>(storage.data())[i] = int16_t(v);
                else storage[i] = uint16_t(v);
            }
    hso_engine_desc desc{};
    desc.volume.voxels = storage.data();
    desc.volume.type = type;
    std::memcpy(desc.volume.dims, dims, sizeof dims);
    static const float spacings[] = {1.0f, 1.0f, 0.1f, 2.5f, 10.0f, 0.5f, 1e-3f, 3.0f};
    for (float &s : desc.volume.spacing) s = spacings[in.ConsumeIntegralInRange<size_t>(0, 7)];
    // A third of the inputs place the volume in the world (hso.h, ORIENTATION): a signed axis
    // permutation or a rotation from a quaternion, about an origin; the camera and the clip
    // planes below are then world space.
    const int placement = in.ConsumeIntegralInRange<int>(0, 5);
    if (placement == 1) {
        static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        const int *p = perms[in.ConsumeIntegralInRange<int>(0, 5)];
        for (int c = 0; c < 3; ++c) desc.volume.direction[3 * p[c] + c] = in.ConsumeBool() ? -1.0f : 1.0f;
    } else if (placement == 2) {
        double q[4], n = 0.0;
        for (double &x : q) {
            x = double(in.ConsumeIntegral<int8_t>());
            n += x * x;
        }
        if (n > 0.0) {
            n = std::sqrt(n);
            const double a = q[0] / n, b = q[1] / n, c = q[2] / n, d = q[3] / n;
            const double r[9] = {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
                                 2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b),
                                 2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b};
            for (int i = 0; i < 9; ++i) desc.volume.direction[i] = float(r[i]);
        }
    }
    if (placement == 1 || placement == 2)
        for (float &o : desc.volume.origin) o = in.ConsumeBool() ? 0.0f : float(in.ConsumeIntegral<int16_t>());
    // A quarter are a brick of a larger volume (hso.h, BRICKS): up to 40 more voxels around
    // them, owning what their ghost layer allows (or, rarely, too much: refused, and skipped).
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
        for (int a = 0; a < 3; ++a) {
            const uint32_t before = in.ConsumeIntegralInRange<uint32_t>(0, 20), after = in.ConsumeIntegralInRange<uint32_t>(0, 20);
            desc.volume.global_dims[a] = before + dims[a] + after;
            desc.volume.brick_offset[a] = before;
            const uint32_t ghost_lo = before ? in.ConsumeIntegralInRange<uint32_t>(0, 2) : 0;
            const uint32_t ghost_hi = after ? in.ConsumeIntegralInRange<uint32_t>(0, 2) : 0;
            desc.volume.owned_first[a] = before + ghost_lo;
            desc.volume.owned_end[a] = before + dims[a] - ghost_hi;
        }
    desc.worker_count = 1;
    desc.octree_levels = in.ConsumeIntegralInRange<uint32_t>(0, 16);
    desc.build_distance_map = 1;
    // A quarter of the inputs render pre-integrated (the table costs ~20 ms per render at 256
    // entries, so not every input).
    const bool preintegrate = in.ConsumeIntegralInRange<int>(0, 3) == 0;
    desc.preintegration = preintegrate ? 1 : 0;
    hso_memory_requirements req;
    if (hso_engine_memory_requirements(&desc, &req) != HSO_OK) return 0;  // e.g. spacings 1000x apart
    void *block = std::aligned_alloc(req.alignment, (req.size + req.alignment - 1) & ~(req.alignment - 1));
    hso_engine *engine = nullptr;
    if (hso_engine_create(&desc, block, req.size, &engine) != HSO_OK) finding("engine creation failed");
    hso_engine_info info;
    hso_engine_get_info(engine, &info);

    // ---- the transfer function
    const uint32_t entries = in.ConsumeBool() ? in.ConsumeIntegralInRange<uint32_t>(1, 8) : 256;
    std::vector<float> rgba(size_t(entries) * 4);
    for (uint32_t i = 0; i < entries; ++i) {
        static const float alphas[] = {0.0f, 0.0f, 0.0f, 1e-6f, 1.0f, 0.5f, 0.05f};
        const int pick = in.ConsumeIntegralInRange<int>(0, 7);
        rgba[4 * i + 0] = float(in.ConsumeIntegral<uint8_t>()) / 255.0f;
        rgba[4 * i + 1] = float(in.ConsumeIntegral<uint8_t>()) / 255.0f;
        rgba[4 * i + 2] = float(in.ConsumeIntegral<uint8_t>()) / 255.0f;
        rgba[4 * i + 3] = pick < 7 ? alphas[pick] : float(in.ConsumeIntegral<uint8_t>()) / 255.0f;
    }
    float window_lo, window_hi;
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
        case 0: window_lo = float(lo), window_hi = float(hi); break;
        case 1: {  // narrower than one voxel value
            window_lo = float(in.ConsumeIntegralInRange<int32_t>(lo, hi)) + 0.25f * float(in.ConsumeIntegralInRange<int>(0, 3));
            window_hi = window_lo + 0.05f + 0.2f * float(in.ConsumeIntegralInRange<int>(0, 4));
            break;
        }
        case 2:
            window_lo = float(in.ConsumeIntegralInRange<int32_t>(lo, hi));
            window_hi = float(in.ConsumeIntegralInRange<int32_t>(lo, hi));
            break;
        default: window_lo = special_or_raw(in, 100.0f), window_hi = special_or_raw(in, 100.0f); break;
    }
    window_lo *= value_scale;
    window_hi *= value_scale;
    const hso_transfer_function_desc tf{rgba.data(), entries, window_lo, window_hi, 0};
    hso_transfer_function_desc applied = tf;   // the table the engine holds (dump_case)
    if (hso_engine_set_transfer_function(engine, &tf) != HSO_OK) {
        // (for float at scale 1e-42 the window's scale is not finite: then the int16 range)
        const float safe_scale = is_float && value_scale < 1e-38f ? 1.0f : value_scale;
        const hso_transfer_function_desc safe{rgba.data(), entries, float(lo) * safe_scale, float(hi) * safe_scale, 0};
        if (hso_engine_set_transfer_function(engine, &safe) != HSO_OK) finding("a valid transfer function was refused");
        applied = safe;
    }

    // ---- the render desc
    hso_render_desc rd{};
    float scale = 1.0f;
    for (uint32_t d : dims) scale = float(d) > scale ? float(d) : scale;
    const int projection = in.ConsumeIntegralInRange<int>(0, 12);
    uint32_t bits = projection <= 10 ? uint32_t(projection % 3) : (projection == 11 ? 3u : 0xffffffffu);
    std::memcpy(&rd.camera.projection, &bits, sizeof bits);
    if (in.ConsumeIntegralInRange<int>(0, 7) != 0) {  // mostly a camera; sometimes the default one
        for (int i = 0; i < 3; ++i) rd.camera.position[i] = special_or_raw(in, scale);
        for (int i = 0; i < 3; ++i) rd.camera.target[i] = in.ConsumeBool() ? 0.5f * float(dims[i] - 1) * desc.volume.spacing[i]
                                                                          : special_or_raw(in, scale);
        for (int i = 0; i < 3; ++i) rd.camera.up[i] = in.ConsumeBool() ? 0.0f : special_or_raw(in, 1.0f);
        static const float fovs[] = {0.0f, 30.0f, 90.0f, 170.0f, 179.0f, 1e-3f, 1e-20f, 60.0f};
        rd.camera.fov_y_degrees = in.ConsumeBool() ? fovs[in.ConsumeIntegralInRange<size_t>(0, 7)] : special_or_raw(in, 90.0f);
        rd.camera.view_height = in.ConsumeBool() ? 0.0f : special_or_raw(in, scale);
    }
    static const float steps[] = {0.0f, 1.0f / 1024.0f, 0.01f, 0.1f, 0.25f, 0.5f, 1.0f, 3.0f, 8.0f, 64.0f, 0.37f};
    rd.step = in.ConsumeIntegralInRange<int>(0, 9) ? steps[in.ConsumeIntegralInRange<size_t>(0, 10)] : special_or_raw(in, 1.0f);
    static const float terminations[] = {0.0f, 1.0f, 0.5f, 1e-6f, 0.99f};
    rd.termination_opacity = terminations[in.ConsumeIntegralInRange<size_t>(0, 4)];
    if (in.ConsumeBool())
        for (float &c : rd.background) c = float(in.ConsumeIntegral<uint8_t>()) / 255.0f;
    rd.shading = in.ConsumeBool() ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    rd.jitter = in.ConsumeIntegralInRange<uint32_t>(0, 4) == 4 ? 2u : uint32_t(in.ConsumeBool());  // 2 is invalid
    rd.preintegrate = preintegrate ? 1 : 0;
    // A projection for a third of the inputs (without shading and pre-integration: a projection
    // refuses them, which the unit tests check), clip planes and a crop box for a quarter.
    const uint32_t mode = in.ConsumeIntegralInRange<uint32_t>(0, 5);
    if (mode >= 4) {
        rd.mode = mode == 4 ? HSO_MODE_MIP : HSO_MODE_MINIP;
        rd.shading = HSO_SHADING_NONE;
        rd.preintegrate = 0;
    }
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
        rd.clip_plane_count = in.ConsumeIntegralInRange<uint32_t>(0, 3);
        for (uint32_t i = 0; i < rd.clip_plane_count; ++i) {
            for (int c = 0; c < 3; ++c) rd.clip_planes[i][c] = special_or_raw(in, 1.0f);
            rd.clip_planes[i][3] = special_or_raw(in, scale);
        }
        rd.crop = in.ConsumeBool() ? 1 : 0;
        for (int a = 0; a < 3; ++a) {  // mostly inside the volume; now and then past it
            rd.crop_box[2 * a] = in.ConsumeIntegralInRange<uint32_t>(0, dims[a]);
            rd.crop_box[2 * a + 1] = in.ConsumeIntegralInRange<uint32_t>(rd.crop_box[2 * a], dims[a]);
        }
    }
    const uint32_t width = in.ConsumeIntegralInRange<uint32_t>(1, 8), height = in.ConsumeIntegralInRange<uint32_t>(1, 8);
    // A label table for a quarter of the inputs (read last, so older inputs keep their meaning):
    // the same entries, each the colour of the voxels whose value is exactly its index.
    const bool labels = in.ConsumeIntegralInRange<int>(0, 3) == 3;
    if (labels) {
        hso_transfer_function_desc lt{rgba.data(), entries, window_lo, window_hi, 1};
        if (hso_engine_set_transfer_function(engine, &lt) != HSO_OK) finding("a valid label table was refused");
        applied = lt;
    }

    // Keep an input's work bounded: rays * (chord / step) lattice points at most ~2e4 per render.
    // An input renders 18 times, and under the fuzz build's coverage instrumentation a float
    // voxel's lattice point costs ~9 us (the per-lane corner loads, each compare traced): at the
    // earlier 2e5, one ray through a 14x16x16 float volume took 8.1 s alone and 13 s beside the
    // other targets, past libFuzzer's 10 s slow-unit report (CI, stop 34;
    // the seed slow-float-ray). At 2e4 the worst input is ~3.2 s alone.
    constexpr double kMaxLatticePoints = 2e4;
    double reference = desc.volume.spacing[0], chord2 = 0;
    for (int i = 0; i < 3; ++i) {
        reference = desc.volume.spacing[i] < reference ? desc.volume.spacing[i] : reference;
        chord2 += double(dims[i]) * desc.volume.spacing[i] * dims[i] * desc.volume.spacing[i];
    }
    const double chord = std::sqrt(chord2) / reference;
    const float step = rd.step == 0.0f ? 0.5f : rd.step;
    if (std::isfinite(step) && step > 0.0f && double(width) * height * (chord / step + 2.0) > kMaxLatticePoints)
        rd.step = float(double(width) * height * (chord + 2.0) / kMaxLatticePoints) + 1.0f / 1024.0f;

    if (const char *dir = std::getenv("HSO_FUZZ_DUMP"))
        dump_case(dir, desc, applied, rd, width, height, n * (is_float ? 4 : (type == HSO_VOXEL_UINT8 ? 1 : 2)));

    // ---- the oracle and every variant
    const size_t count = size_t(width) * height * 4;
    std::vector<float> ref(count, -7.0f), img(count);
    hso_image im{ref.data(), width, height, 0, HSO_FORMAT_RGBA32F};
    rd.accelerator = HSO_ACCEL_NONE;
    hso_render_stats rs;
    const hso_status status = hso_render(engine, &rd, &im, &rs);
    const float used_step = rd.step == 0.0f ? 0.5f : rd.step;
    if (labels && (rd.mode == HSO_MODE_MIP || rd.mode == HSO_MODE_MINIP || rd.preintegrate) && status == HSO_OK)
        finding("a label table rendered a projection or pre-integrated");
    if (status == HSO_OK) {
        for (float p : ref)
            if (!(p >= 0.0f && p <= 1.0f + 1e-5f)) finding("a pixel of the unaccelerated image is " + std::to_string(p));
        if (rs.rays != uint64_t(width) * height) finding("rays != width * height");
        if (rs.samples != rs.lattice_points || rs.node_visits != 0 || rs.skipped != 0) finding("NONE counters");
        if (double(rs.lattice_points) > double(rs.rays_hit) * (chord / used_step + 2.0))
            finding("NONE: " + std::to_string(rs.lattice_points) + " lattice points for " + std::to_string(rs.rays_hit) +
                    " rays, chord " + std::to_string(chord) + " step " + std::to_string(used_step));
    } else {
        for (float p : ref)
            if (p != -7.0f) finding("a failed render wrote the image");
        if (rs.rays != 0 || rs.lattice_points != 0) finding("a failed render left stats");
    }
    for (int av = 0; av < 17; ++av) {
        hso_accelerator accel = av < 8 ? HSO_ACCEL_OCTREE : (av < 16 ? HSO_ACCEL_HALF_SKEWED : HSO_ACCEL_DISTANCE_MAP);
        rd.accelerator = accel;
        rd.leap = (av & 4) ? HSO_LEAP_EXACT : HSO_LEAP_TEMPLATE;
        rd.resume = hso_resume(1 + (av & 3));
        const std::string name = variant_name(accel, rd.leap, rd.resume);
        std::fill(img.begin(), img.end(), -7.0f);
        im.pixels = img.data();
        hso_render_stats s;
        const hso_status vs = hso_render(engine, &rd, &im, &s);
        if (vs != status)
            finding(name + ": status " + hso_status_string(vs) + ", unaccelerated " + hso_status_string(status));
        if (status != HSO_OK) continue;
        for (size_t i = 0; i < count; ++i)
            if (std::memcmp(&img[i], &ref[i], sizeof(float)) != 0)
                finding(name + ": pixel (" + std::to_string(i / 4 % width) + ", " + std::to_string(i / 4 / width) +
                        ") channel " + std::to_string(i % 4) + " is " + std::to_string(img[i]) + ", unaccelerated " +
                        std::to_string(ref[i]));
        if (s.rays != rs.rays || s.rays_hit != rs.rays_hit || s.lattice_points != rs.lattice_points ||
            s.terminated != rs.terminated)
            finding(name + ": rays, hits, lattice points or terminations differ from NONE");
        if (s.samples + s.skipped != s.lattice_points) finding(name + ": samples + skipped != lattice points");
        if (s.samples > rs.samples || s.leaps > s.skipped) finding(name + ": more samples than NONE, or leaps > skipped");
        if (accel == HSO_ACCEL_DISTANCE_MAP) {
            // A terminated ray looks up at most the rest of its run past the terminating point.
            // Pre-integrated, the terminating point may be the skipped point just before a run
            // (the segment reaching into the run terminated it), so the whole run lies past it:
            // HSO_LONG_RUN_POINTS, as hso.h states (found by this fuzzer with float32 voxels).
            const uint64_t look_ahead = HSO_LONG_RUN_POINTS - (preintegrate ? 0 : 1);
            if (s.node_visits > s.lattice_points + look_ahead * s.terminated)
                finding(name + ": more map lookups than lattice points plus a run's look-ahead per terminated ray");
        } else {
            const uint64_t top = info.octree_levels;
            if (s.node_visits > 3 * top * (s.lattice_points + HSO_LONG_RUN_POINTS * s.terminated))
                finding(name + ": node visits above 3 * levels * (points + HSO_LONG_RUN_POINTS * terminated)");
            if (s.level_shifts_down < s.level_shifts_up || s.level_shifts_down - s.level_shifts_up > s.rays_hit * (top - 1))
                finding(name + ": level shifts out of bounds");
        }
    }
    hso_engine_destroy(engine);
    std::free(block);
    return 0;
}
