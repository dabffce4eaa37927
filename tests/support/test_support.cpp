#include "test_support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <sys/stat.h>

#include "common/zlib/volume_file.h"
#include "support/data_skip.h"

#ifndef HSO_DATA_DIR
#error "HSO_DATA_DIR must be defined by the build"
#endif

namespace hso_test {

int32_t Volume::get(uint32_t x, uint32_t y, uint32_t z) const {
    const size_t i = x + size_t(dims[0]) * (y + size_t(dims[1]) * z);
    if (type == HSO_VOXEL_UINT8) return reinterpret_cast<const uint8_t *>(storage.data())[i];
    if (type == HSO_VOXEL_INT16) return reinterpret_cast<const int16_t *>(storage.data())[i];
    return storage[i];
}

float Volume::get_float(uint32_t x, uint32_t y, uint32_t z) const {
    float v;
    std::memcpy(&v, reinterpret_cast<const unsigned char *>(storage.data()) +
                        4 * (x + size_t(dims[0]) * (y + size_t(dims[1]) * z)), 4);
    return v;
}

Volume make_float_volume(uint32_t nx, uint32_t ny, uint32_t nz, const std::function<float(uint32_t, uint32_t, uint32_t)> &f) {
    Volume v;
    v.type = HSO_VOXEL_FLOAT32;
    v.dims[0] = nx;
    v.dims[1] = ny;
    v.dims[2] = nz;
    v.storage.resize(v.bytes() / 2);  // vector storage is 16-byte aligned: fine for float
    unsigned char *out = reinterpret_cast<unsigned char *>(v.storage.data());
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                const float value = f(x, y, z);
                std::memcpy(out + 4 * (x + size_t(nx) * (y + size_t(ny) * z)), &value, 4);
            }
    return v;
}

Volume make_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz,
                   const std::function<int32_t(uint32_t, uint32_t, uint32_t)> &f) {
    Volume v;
    v.type = type;
    v.dims[0] = nx;
    v.dims[1] = ny;
    v.dims[2] = nz;
    v.storage.resize((v.bytes() + 1) / 2);
    int32_t lo = 0, hi = 255;
    if (type == HSO_VOXEL_UINT16) hi = 65535;
    if (type == HSO_VOXEL_INT16) lo = -32768, hi = 32767;
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                int32_t value = f(x, y, z);
                value = value < lo ? lo : (value > hi ? hi : value);
                const size_t i = x + size_t(nx) * (y + size_t(ny) * z);
                if (type == HSO_VOXEL_UINT8)
                    reinterpret_cast<uint8_t *>(v.storage.data())[i] = uint8_t(value);
                else if (type == HSO_VOXEL_INT16)
                    reinterpret_cast<int16_t *>(v.storage.data())[i] = int16_t(value);
                else
                    v.storage[i] = uint16_t(value);
            }
    return v;
}

static std::string data_file(const std::string &file) { return data_dir() + "/" + file; }

bool have_dataset(const std::string &file) {
    struct stat st;
    return stat(data_file(file).c_str(), &st) == 0;
}

Volume load_dataset(const std::string &file) {
    const hso_tools::VolumeFile f = hso_tools::load_volume(data_file(file), hso_tools::VolumeOverrides{});
    Volume v;
    v.type = f.type;
    std::memcpy(v.dims, f.dims, sizeof v.dims);
    std::memcpy(v.spacing, f.spacing, sizeof v.spacing);
    v.storage = f.storage;
    v.name = f.name;
    return v;
}

static hso_simd parse_test_simd() {
    const char *value = std::getenv("HSO_TEST_SIMD");
    if (!value || !*value) return HSO_SIMD_AUTO;
    for (hso_simd level : {HSO_SIMD_AUTO, HSO_SIMD_SCALAR, HSO_SIMD_AVX2, HSO_SIMD_AVX512})
        if (std::strcmp(value, simd_level_name(level)) == 0) return level;
    std::fprintf(stderr, "HSO_TEST_SIMD=%s: expected auto, scalar, avx2 or avx512\n", value);
    std::exit(2);
}

hso_simd test_simd_level() {
    static const hso_simd level = parse_test_simd();
    return level;
}

static bool parse_test_scope() {
    const char *value = std::getenv("HSO_TEST_SCOPE");
    if (!value || !*value || std::strcmp(value, "full") == 0) return false;
    if (std::strcmp(value, "reduced") == 0) return true;
    std::fprintf(stderr, "HSO_TEST_SCOPE=%s: expected full or reduced\n", value);
    std::exit(2);
}

bool reduced_scope() {
    static const bool reduced = parse_test_scope();
    return reduced;
}

const char *simd_level_name(hso_simd level) {
    switch (level) {
        case HSO_SIMD_AUTO: return "auto";
        case HSO_SIMD_SCALAR: return "scalar";
        case HSO_SIMD_AVX2: return "avx2";
        case HSO_SIMD_AVX512: return "avx512";
        default: return "unknown";
    }
}

bool simd_level_available(hso_simd level) {
    static const uint8_t voxel = 0;
    hso_engine_desc d{};
    d.volume.voxels = &voxel;
    d.volume.dims[0] = d.volume.dims[1] = d.volume.dims[2] = 1;
    d.simd = level;
    hso_memory_requirements req;
    return hso_engine_memory_requirements(&d, &req) != HSO_ERROR_SIMD_UNSUPPORTED;
}

std::vector<hso_simd> available_simd_levels() {
    std::vector<hso_simd> levels;
    for (hso_simd level : {HSO_SIMD_SCALAR, HSO_SIMD_AVX2, HSO_SIMD_AVX512})
        if (simd_level_available(level)) levels.push_back(level);
    return levels;
}

hso_engine_desc engine_desc(const Volume &v, uint32_t workers, bool distance_map, uint32_t levels) {
    hso_engine_desc d{};
    d.simd = test_simd_level();
    d.volume.voxels = v.data();
    d.volume.type = v.type;
    for (int a = 0; a < 3; ++a) {
        d.volume.dims[a] = v.dims[a];
        d.volume.spacing[a] = v.spacing[a];
    }
    d.worker_count = workers;
    d.build_distance_map = distance_map ? 1 : 0;
    d.octree_levels = levels;
    return d;
}

Engine::Engine(const hso_engine_desc &desc) {
    hso_memory_requirements req;
    status_ = hso_engine_memory_requirements(&desc, &req);
    if (status_ != HSO_OK) return;
    size_ = req.size;
    raw_.reset(new unsigned char[req.size + req.alignment]);
    unsigned char *aligned = raw_.get();
    aligned += (req.alignment - reinterpret_cast<uintptr_t>(aligned) % req.alignment) % req.alignment;
    status_ = hso_engine_create(&desc, aligned, req.size, &engine_);
}

Engine::~Engine() { hso_engine_destroy(engine_); }

hso_transfer_function_desc Table::desc() const {
    hso_transfer_function_desc d{};
    d.rgba = rgba.data();
    d.entry_count = uint32_t(rgba.size() / 4);
    d.window_lo = lo;
    d.window_hi = hi;
    d.labels = labels;
    return d;
}

Table label_table(uint32_t entries, uint32_t seed) {
    Table t;
    t.labels = 1;
    t.lo = 0;
    t.hi = 0;  // ignored for a label table
    t.rgba.assign(size_t(entries) * 4, 0.0f);
    for (uint32_t v = 1; v < entries; ++v) {
        const uint32_t h = hash3(v, seed, 7, 3);
        float *e = &t.rgba[4 * size_t(v)];
        e[0] = float(h % 251) / 250.0f;
        e[1] = float((h >> 8) % 251) / 250.0f;
        e[2] = float((h >> 16) % 251) / 250.0f;
        e[3] = v % 5 == 0 ? 0.0f : 0.15f + 0.75f * float((h >> 24) % 101) / 100.0f;
    }
    return t;
}

Volume label_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, uint32_t seed) {
    const auto label = [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const uint32_t h = hash3(x, y, z, seed);
        if (h % 29 == 0 && x < nx / 2) return int32_t(1 + (h >> 8) % 12);  // noise in one half only
        if (x >= nx / 2 && x < nx / 2 + 4 && y < ny / 2 && z < nz / 2) return 6;  // a slab on octant faces
        const double cx = 0.45 * nx, cy = 0.5 * ny, cz = 0.5 * nz;
        const double d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)) /
                          (0.16 * double(nx) * double(nx) + 1.0);
        if (d2 < 0.15) return 3;
        if (d2 < 0.4) return x < cx ? 1 : 2;   // two labels meeting at a plane, around label 3
        if (d2 < 0.7) return 4;
        if (z < 2 && y >= ny / 3) return 7;     // a thin sheet on the volume's face
        return 0;
    };
    if (type == HSO_VOXEL_FLOAT32)
        return make_float_volume(nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> float {
            const uint32_t h = hash3(x, y, z, seed + 17);
            switch (x < nx / 2 ? h % 23 : 22) {
                case 0: return 2.5f;
                case 1: return __builtin_nanf("");
                case 2: return __builtin_inff();
                case 3: return -1.0f;
                case 4: return 1e30f;
                default: return float(label(x, y, z));
            }
        });
    return make_volume(type, nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const uint32_t h = x < nx / 2 ? hash3(x, y, z, seed + 17) : 22;
        if (h % 23 == 0 && type == HSO_VOXEL_INT16) return -3;
        if (h % 23 == 1 && type != HSO_VOXEL_UINT8) return 30000;
        if (h % 23 == 2) return 255;
        return label(x, y, z);
    });
}

Table ramp_table(float lo, float hi, float alpha, uint32_t entries) {
    Table t;
    t.lo = lo;
    t.hi = hi;
    for (uint32_t i = 0; i < entries; ++i) {
        const float f = float(i) / float(entries - 1);
        t.rgba.insert(t.rgba.end(), {0.3f + 0.7f * f, 0.8f - 0.5f * f, 1.0f - f, alpha * f});
    }
    return t;
}

Table band_table(float window_lo, float window_hi, float lo, float hi, float alpha, uint32_t entries) {
    Table t;
    t.lo = window_lo;
    t.hi = window_hi;
    for (uint32_t i = 0; i < entries; ++i) {
        const float s = window_lo + (window_hi - window_lo) * float(i) / float(entries - 1);
        const bool in = s >= lo && s <= hi;
        t.rgba.insert(t.rgba.end(), {0.9f, 0.7f, 0.5f, in ? alpha : 0.0f});
    }
    return t;
}

Table constant_table(float r, float g, float b, float alpha) {
    Table t;
    t.lo = 0;
    t.hi = 1;
    t.rgba = {r, g, b, alpha};
    return t;
}

void set_table(const Engine &e, const Table &t) {
    const hso_transfer_function_desc d = t.desc();
    const hso_status s = hso_engine_set_transfer_function(e.get(), &d);
    if (s != HSO_OK) throw std::runtime_error(std::string("set_transfer_function: ") + hso_status_string(s));
}

hso_camera orbit(const Volume &v, double azimuth, double elevation, double distance, bool ortho, double fov) {
    const double pi = 3.14159265358979323846;
    const double az = azimuth * pi / 180.0, el = elevation * pi / 180.0;
    double centre[3], diag2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double lo = -0.5 * v.spacing[a], hi = (v.dims[a] - 0.5) * v.spacing[a];
        centre[a] = 0.5 * (lo + hi);
        diag2 += (hi - lo) * (hi - lo);
    }
    const double diag = std::sqrt(diag2);
    const double dir[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    const double up[3] = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
    hso_camera c{};
    c.projection = ortho ? HSO_PROJECTION_ORTHOGRAPHIC : HSO_PROJECTION_PERSPECTIVE;
    for (int a = 0; a < 3; ++a) {
        c.position[a] = float(centre[a] + distance * diag * dir[a]);
        c.target[a] = float(centre[a]);
        c.up[a] = float(up[a]);
    }
    c.fov_y_degrees = float(fov);
    c.view_height = ortho ? float(diag) : 0.0f;
    return c;
}

static void render_into(const Engine &e, const hso_render_desc &rd, void *pixels, uint32_t w, uint32_t h,
                        hso_pixel_format f, hso_render_stats *stats) {
    hso_image im{};
    im.pixels = pixels;
    im.width = w;
    im.height = h;
    im.format = f;
    const hso_status s = hso_render(e.get(), &rd, &im, stats);
    if (s != HSO_OK) throw std::runtime_error(std::string("hso_render: ") + hso_status_string(s));
}

std::vector<float> render_f32(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h,
                              hso_render_stats *stats) {
    std::vector<float> px(size_t(w) * h * 4, -1.0f);
    render_into(e, rd, px.data(), w, h, HSO_FORMAT_RGBA32F, stats);
    return px;
}

std::vector<uint8_t> render_u8(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h,
                               hso_render_stats *stats) {
    std::vector<uint8_t> px(size_t(w) * h * 4, 0xCD);
    render_into(e, rd, px.data(), w, h, HSO_FORMAT_RGBA8, stats);
    return px;
}

float largest_difference(const std::vector<float> &a, const std::vector<float> &b) {
    float worst = 0.0f;
    for (size_t i = 0; i < a.size(); ++i) worst = std::fmax(worst, std::fabs(a[i] - b[i]));
    return worst;
}

bool same_bits(const std::vector<float> &a, const std::vector<float> &b, size_t *first) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) {
            if (first) *first = i;
            return false;
        }
    return true;
}

namespace {

struct Counter {
    const char *name;
    uint64_t hso_render_stats::*field;
};

// Every field of hso_render_stats but nanoseconds (the one that is not deterministic).
const Counter kCounters[] = {
    {"rays", &hso_render_stats::rays},
    {"rays_hit", &hso_render_stats::rays_hit},
    {"lattice_points", &hso_render_stats::lattice_points},
    {"samples", &hso_render_stats::samples},
    {"node_visits", &hso_render_stats::node_visits},
    {"level_shifts_down", &hso_render_stats::level_shifts_down},
    {"level_shifts_up", &hso_render_stats::level_shifts_up},
    {"leaps", &hso_render_stats::leaps},
    {"skipped", &hso_render_stats::skipped},
    {"runs", &hso_render_stats::runs},
    {"terminated", &hso_render_stats::terminated},
};
// A field added to hso_render_stats must be added above (12 fields of 8 bytes today).
static_assert(sizeof(hso_render_stats) == (sizeof kCounters / sizeof kCounters[0] + 1) * sizeof(uint64_t),
              "hso_render_stats changed: update kCounters");

}  // namespace

bool same_counters(const hso_render_stats &a, const hso_render_stats &b, std::string *why) {
    for (const Counter &c : kCounters)
        if (a.*c.field != b.*c.field) {
            if (why) *why = std::string(c.name) + " " + std::to_string(a.*c.field) + " vs " + std::to_string(b.*c.field);
            return false;
        }
    return true;
}

std::string counters_text(const hso_render_stats &s) {
    std::string text;
    for (const Counter &c : kCounters) text += (text.empty() ? "" : " ") + std::string(c.name) + " " + std::to_string(s.*c.field);
    return text;
}

uint64_t fnv1a(const void *data, size_t bytes) {
    const unsigned char *p = static_cast<const unsigned char *>(data);
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

std::string Variant::name() const {
    static const char *accels[] = {"", "none", "octree", "half-skewed", "distance-map"};
    static const char *leaps[] = {"", "template", "exact"};
    static const char *resumes[] = {"", "top", "stay", "up-one", "climb", "highest"};
    return std::string(accels[accel]) + "/" + leaps[leap] + "/" + resumes[resume];
}

std::vector<Variant> accelerated_variants(bool with_distance_map) {
    std::vector<Variant> v;
    for (hso_accelerator a : {HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED})
        for (hso_leap l : {HSO_LEAP_TEMPLATE, HSO_LEAP_EXACT})
            for (hso_resume r :
                 {HSO_RESUME_TOP, HSO_RESUME_STAY, HSO_RESUME_UP_ONE, HSO_RESUME_CLIMB, HSO_RESUME_HIGHEST})
                v.push_back({a, l, r});
    if (with_distance_map) v.push_back({HSO_ACCEL_DISTANCE_MAP, HSO_LEAP_EXACT, HSO_RESUME_UP_ONE});
    return v;
}

hso_camera look(bool ortho, const double eye[3], const double target[3], const double up[3], double fov_or_height) {
    hso_camera c{};
    c.projection = ortho ? HSO_PROJECTION_ORTHOGRAPHIC : HSO_PROJECTION_PERSPECTIVE;
    for (int a = 0; a < 3; ++a) {
        c.position[a] = float(eye[a]);
        c.target[a] = float(target[a]);
        c.up[a] = float(up[a]);
    }
    if (ortho)
        c.view_height = float(fov_or_height);
    else
        c.fov_y_degrees = float(fov_or_height);
    return c;
}

uint32_t hash3(uint32_t x, uint32_t y, uint32_t z, uint32_t seed) {
    uint32_t h = (x * 73856093u) ^ (y * 19349663u) ^ (z * 83492791u) ^ (seed * 2654435761u);
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return h;
}

Range type_range(hso_voxel_type type) {
    if (type == HSO_VOXEL_UINT16) return {0, 65535};
    if (type == HSO_VOXEL_INT16) return {-32768, 32767};
    return {0, 255};
}

}  // namespace hso_test
