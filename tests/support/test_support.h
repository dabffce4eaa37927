// Shared helpers for the doctest suites: procedural and real volumes, an engine in test-owned
// memory, transfer functions, cameras and rendering into float images.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace hso_test {

struct Volume {
    hso_voxel_type type = HSO_VOXEL_UINT8;
    uint32_t dims[3] = {1, 1, 1};
    float spacing[3] = {1, 1, 1};
    std::vector<uint16_t> storage;  // tightly packed voxels of `type`
    std::string name;

    const void *data() const { return storage.data(); }
    size_t voxel_bytes() const { return type == HSO_VOXEL_UINT8 ? 1 : (type == HSO_VOXEL_FLOAT32 ? 4 : 2); }
    size_t bytes() const { return size_t(dims[0]) * dims[1] * dims[2] * voxel_bytes(); }
    int32_t get(uint32_t x, uint32_t y, uint32_t z) const;  // integer types
    float get_float(uint32_t x, uint32_t y, uint32_t z) const;  // HSO_VOXEL_FLOAT32
};

// A volume whose voxel (x, y, z) holds f(x, y, z) (clamped to the type's range).
Volume make_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz,
                   const std::function<int32_t(uint32_t, uint32_t, uint32_t)> &f);

// A float32 volume whose voxel (x, y, z) holds f(x, y, z) exactly (NaN and inf included).
Volume make_float_volume(uint32_t nx, uint32_t ny, uint32_t nz, const std::function<float(uint32_t, uint32_t, uint32_t)> &f);

// Datasets from data_dir() (support/data_skip.h). have_dataset() is false when the directory is
// missing (a machine without ../shared/data): tests that need one skip with
// skip_for_missing_data(), so the binary is reported skipped, not passed.
bool have_dataset(const std::string &file);
Volume load_dataset(const std::string &file);

// The SIMD level the suites run at, from the environment variable HSO_TEST_SIMD (auto, scalar,
// avx2 or avx512; unset or empty = auto), so ctest can run one binary once per level. Any other
// value is a fatal error (a message on stderr, exit status 2): a typo must not silently test
// the default level.
hso_simd test_simd_level();
const char *simd_level_name(hso_simd level);  // "auto", "scalar", "avx2", "avx512"
// Whether this CPU (and build) has the level: the memory query of a tiny desc does not answer
// HSO_ERROR_SIMD_UNSUPPORTED. HSO_SIMD_AUTO is always available.
bool simd_level_available(hso_simd level);
// HSO_TEST_SCOPE=reduced (unset or "full": false; any other value is fatal, as for
// HSO_TEST_SIMD): the suites that sweep every scene for each variant take a representative few
// scenes (each kind of ray: axis-aligned on octant faces, grazing the faces, oblique
// perspective, from inside). CI's sanitizer builds use it at the SIMD levels below the widest;
// the plain build runs the full sweep at every level, the sanitizers at the widest.
bool reduced_scope();
// The explicit levels this CPU has, scalar first.
std::vector<hso_simd> available_simd_levels();

// A desc for the volume at test_simd_level().
hso_engine_desc engine_desc(const Volume &v, uint32_t workers = 2, bool distance_map = false,
                            uint32_t levels = 0);

// An engine living in a test-owned, 64-byte aligned block.
class Engine {
   public:
    explicit Engine(const hso_engine_desc &desc);
    ~Engine();
    Engine(const Engine &) = delete;
    Engine &operator=(const Engine &) = delete;
    hso_engine *get() const { return engine_; }
    size_t size() const { return size_; }
    hso_status status() const { return status_; }

   private:
    std::unique_ptr<unsigned char[]> raw_;
    hso_engine *engine_ = nullptr;
    size_t size_ = 0;
    hso_status status_ = HSO_OK;
};

// Transfer functions as tables. ramp: alpha rises linearly from 0 at lo to `alpha` at hi.
struct Table {
    std::vector<float> rgba;
    float lo = 0, hi = 1;
    uint32_t labels = 0;  // hso_transfer_function_desc.labels
    hso_transfer_function_desc desc() const;
};
// A label table (labels = 1) of `entries` entries: 0 transparent (background), every fifth
// label transparent too, the rest distinct colours with opacity 0.15 .. 0.9 (from seed).
Table label_table(uint32_t entries, uint32_t seed = 1);
// A label volume of `type`: background 0, nested and touching blobs of labels 1 .. 7 (sharp
// boundaries at octant faces); in the half x < nx / 2 only, one voxel in 29 replaced by a label
// 1 .. 12 (some beyond an 8-entry table) and values no small table holds: 255, negative (int16),
// large (uint16, int16), non-whole, NaN and infinite (float32).
Volume label_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, uint32_t seed = 1);
Table ramp_table(float lo, float hi, float alpha, uint32_t entries = 256);
// Opaque-ish band: zero outside [lo, hi], `alpha` inside (an isosurface-like function).
Table band_table(float window_lo, float window_hi, float lo, float hi, float alpha, uint32_t entries = 256);
Table constant_table(float r, float g, float b, float alpha);
void set_table(const Engine &e, const Table &t);

// A camera from two points and an up vector: fov_or_height is the vertical field of view in
// degrees (perspective) or the view height (orthographic).
hso_camera look(bool ortho, const double eye[3], const double target[3], const double up[3], double fov_or_height);

// Orbit camera about the volume centre (index space x spacing), as hso-render builds it.
hso_camera orbit(const Volume &v, double azimuth, double elevation, double distance, bool ortho,
                 double fov = 30.0);

std::vector<float> render_f32(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h,
                              hso_render_stats *stats = nullptr);
std::vector<uint8_t> render_u8(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h,
                               hso_render_stats *stats = nullptr);

// One accelerated configuration to compare with HSO_ACCEL_NONE. accelerated_variants: both
// octree methods with every leap mode and resume policy, then (optionally) the distance map.
struct Variant {
    hso_accelerator accel;
    hso_leap leap;
    hso_resume resume;
    std::string name() const;  // "octree/exact/up-one"
};
std::vector<Variant> accelerated_variants(bool with_distance_map = true);

// The largest absolute difference between two images' floats (same size).
float largest_difference(const std::vector<float> &a, const std::vector<float> &b);

// Bitwise image equality, and the first differing float (for messages).
bool same_bits(const std::vector<float> &a, const std::vector<float> &b, size_t *first = nullptr);

// Every deterministic counter of hso_render_stats (all but nanoseconds) is equal; otherwise
// *why names the first that differs with both values ("samples 812 vs 809").
bool same_counters(const hso_render_stats &a, const hso_render_stats &b, std::string *why = nullptr);
// All deterministic counters on one line, for failure messages.
std::string counters_text(const hso_render_stats &s);

uint64_t fnv1a(const void *data, size_t bytes);

// A well-mixed hash of a voxel position and a seed (noise in procedural volumes).
uint32_t hash3(uint32_t x, uint32_t y, uint32_t z, uint32_t seed);

// The value range of a voxel type.
struct Range {
    int32_t lo, hi;
};
Range type_range(hso_voxel_type type);

}  // namespace hso_test
