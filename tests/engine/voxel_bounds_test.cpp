// No level reads a byte outside the voxel array, [first voxel, last voxel's last byte]: the
// SIMD kernels load x-adjacent voxel pairs (engine/src/integrate/sample_lanes.h), and a pair loaded one
// voxel too far, or a 32-bit load of a uint8 pair, would touch the byte just past the last voxel
// or just before the first. Each array is placed with mmap so that the byte after its last
// voxel byte is the first byte of a PROT_NONE page, or (separately) so that its first voxel is
// the first byte after one; any such read faults and ends the test, which is the check. Shapes
// 1x1x1 .. 17x9x4, with and without row / slice strides (padding inside the array filled with
// garbage), uint8 / uint16 / int16, every level, every accelerator, shading off and on, cameras
// aimed at the corners (the last voxel among them) and inside the volume. Images and counters
// must also equal the scalar level's. The voxel pages are read-only while engines exist, so a
// write to the voxels faults too.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/core/volume.h"
#include "simd/level_compare.h"

using namespace hso_levels;

namespace {

// ------------------------------------------------------------------------------------------
// Which case faulted: doctest reports a crash with the test case's name, but its INFO and
// CAPTURE context is per thread and the fault may come from a worker thread the engine
// started. So the case is kept in one global buffer and printed by a SIGSEGV handler, which
// then puts the previous handler back (doctest's, or the sanitizer's) and returns, so the
// faulting load runs again and that handler reports the crash as usual.
// ------------------------------------------------------------------------------------------

char g_case[512] = "(before the first case)";
struct sigaction g_previous_segv;

void on_segv(int, siginfo_t *, void *) {
    static const char head[] = "\nvoxel_bounds: SIGSEGV, a read outside the voxel array? case: ";
    ssize_t ignored = write(2, head, sizeof head - 1);
    ignored = write(2, g_case, strnlen(g_case, sizeof g_case));
    ignored = write(2, "\n", 1);
    (void)ignored;
    sigaction(SIGSEGV, &g_previous_segv, nullptr);
}

void install_fault_reporter() {
    static bool installed = false;
    if (installed) return;
    installed = true;
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_sigaction = on_segv;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    sigaction(SIGSEGV, &action, &g_previous_segv);
}

void set_case(const std::string &what) { std::snprintf(g_case, sizeof g_case, "%s", what.c_str()); }

// ------------------------------------------------------------------------------------------
// A voxel array between inaccessible pages
// ------------------------------------------------------------------------------------------

enum class Guard { after_last_voxel, before_first_voxel };

// `span` bytes, either ending exactly at a PROT_NONE page or starting exactly after one. The
// accessible bytes around the array (in its pages) hold garbage.
class GuardedBytes {
   public:
    GuardedBytes(size_t span, Guard guard) : span_(span) {
        const size_t page = size_t(sysconf(_SC_PAGESIZE));
        const size_t data_pages = (span + page - 1) / page;
        mapped_ = (data_pages + 1) * page;
        void *base = mmap(nullptr, mapped_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        REQUIRE_MESSAGE(base != MAP_FAILED, "mmap: " << std::strerror(errno));
        base_ = static_cast<unsigned char *>(base);
        std::memset(base_, 0xA7, mapped_);
        unsigned char *guard_page = guard == Guard::after_last_voxel ? base_ + data_pages * page : base_;
        REQUIRE(mprotect(guard_page, page, PROT_NONE) == 0);
        data_ = guard == Guard::after_last_voxel ? guard_page - span : base_ + page;
        data_pages_ = guard == Guard::after_last_voxel ? base_ : base_ + page;
        data_bytes_ = data_pages * page;
    }
    ~GuardedBytes() { munmap(base_, mapped_); }
    GuardedBytes(const GuardedBytes &) = delete;
    GuardedBytes &operator=(const GuardedBytes &) = delete;

    unsigned char *data() const { return data_; }
    size_t span() const { return span_; }
    // Read-only from here on: the engine must not write the voxels either.
    void seal() const { REQUIRE(mprotect(data_pages_, data_bytes_, PROT_READ) == 0); }

   private:
    unsigned char *base_ = nullptr, *data_ = nullptr, *data_pages_ = nullptr;
    size_t mapped_ = 0, span_ = 0, data_bytes_ = 0;
};

// A volume written into guarded memory: values over the type's whole range (the corners
// included, so the voxels next to the guard page are visible), padding left as garbage.
struct GuardedVolume {
    hso_engine_desc desc{};
    std::unique_ptr<GuardedBytes> bytes;
};

GuardedVolume guarded_volume(hso_voxel_type type, const uint32_t dims[3], bool strided, Guard guard) {
    const size_t vb = type == HSO_VOXEL_UINT8 ? 1 : 2;
    // Strides with padding of 3 voxels a row and 2 a slice; the array ends at the last voxel
    // all the same, so the padding of its last row is not part of it.
    const size_t row = (dims[0] + (strided ? 3 : 0)) * vb;
    const size_t slice = dims[1] * row + (strided ? 2 * vb : 0);
    const size_t span = (dims[0] - 1) * vb + (dims[1] - 1) * row + (dims[2] - 1) * slice + vb;
    GuardedVolume g;
    g.bytes = std::make_unique<GuardedBytes>(span, guard);
    unsigned char *p = g.bytes->data();
    for (size_t i = 0; i < span; ++i) p[i] = (unsigned char)(0xF0 ^ (i * 37));  // padding garbage
    const Range r = type_range(type);
    for (uint32_t z = 0; z < dims[2]; ++z)
        for (uint32_t y = 0; y < dims[1]; ++y)
            for (uint32_t x = 0; x < dims[0]; ++x) {
                const uint32_t h = hash3(x, y, z, 5);
                // Mostly the upper half of the range, so a band over it shows most voxels.
                int32_t value = r.lo + int32_t(h % uint32_t(r.hi - r.lo + 1));
                if (h & 0x100) value = r.hi - int32_t((h >> 9) % uint32_t((r.hi - r.lo) / 3 + 1));
                unsigned char *at = p + x * vb + y * row + z * slice;
                if (vb == 1) {
                    *at = uint8_t(value);
                } else {
                    const uint16_t bits = uint16_t(value);  // two's complement for int16
                    std::memcpy(at, &bits, 2);
                }
            }
    g.bytes->seal();
    g.desc.volume.voxels = p;
    g.desc.volume.type = type;
    std::memcpy(g.desc.volume.dims, dims, sizeof g.desc.volume.dims);
    g.desc.volume.row_stride = strided ? row : 0;
    g.desc.volume.slice_stride = strided ? slice : 0;
    g.desc.worker_count = 2;
    g.desc.build_distance_map = 1;
    return g;
}

// ------------------------------------------------------------------------------------------
// Cameras at the corners and inside
// ------------------------------------------------------------------------------------------

struct Shot {
    std::string what;
    hso_camera camera;
};

// From outside each of the 8 corners, aimed at the corner voxel's centre (the last voxel is
// corner 7), alternately orthographic and perspective; then from inside: at the centre, and at
// the last voxel's centre looking back at the first.
std::vector<Shot> corner_shots(const uint32_t dims[3]) {
    std::vector<Shot> shots;
    const double up[3] = {0.1, 0.3, 1.0};  // off every axis and diagonal: never parallel to a view
    double diag = 0;
    for (int a = 0; a < 3; ++a) diag += double(dims[a]) * dims[a];
    diag = std::sqrt(diag) + 1.0;
    for (int corner = 0; corner < 8; ++corner) {
        double target[3], eye[3];
        for (int a = 0; a < 3; ++a) {
            const bool high = (corner >> a) & 1;
            target[a] = high ? dims[a] - 1.0 : 0.0;
            // Off the exact diagonal (1.0, 0.8, 0.6), so rays cross the corner cell obliquely.
            eye[a] = target[a] + (high ? 1.0 : -1.0) * (1.0 - 0.2 * a) * 2.0 * diag;
        }
        const bool ortho = corner % 2 == 0;
        shots.push_back({"corner " + std::to_string(corner) + (ortho ? " ortho" : " perspective"),
                         look(ortho, eye, target, up, ortho ? 2.5 : 8.0)});
    }
    double centre[3], last[3], first[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * (dims[a] - 1);
        last[a] = dims[a] - 1.0;
    }
    double ahead[3] = {centre[0] + 1.0, centre[1] + 0.7, centre[2] + 0.4};
    shots.push_back({"inside at the centre", look(false, centre, ahead, up, 120.0)});
    if (dims[0] * dims[1] * dims[2] > 1) {
        shots.push_back({"inside at the last voxel, looking at the first", look(false, last, first, up, 100.0)});
    } else {
        const double away[3] = {-1.0, -0.6, -0.3};
        shots.push_back({"inside the only voxel, looking out", look(false, last, away, up, 100.0)});
    }
    return shots;
}

// The four accelerators (their default leap and resume), the accelerated ones with every leap
// and resume in turn across the shots.
std::vector<Variant> variants_for_shot(size_t shot) {
    const std::vector<Variant> accelerated = accelerated_variants(false);
    return {{HSO_ACCEL_NONE, HSO_LEAP_EXACT, HSO_RESUME_UP_ONE},
            accelerated[(2 * shot) % accelerated.size()],
            accelerated[(2 * shot + accelerated.size() / 2 + 1) % accelerated.size()],
            {HSO_ACCEL_DISTANCE_MAP, HSO_LEAP_EXACT, HSO_RESUME_UP_ONE}};
}

}  // namespace

TEST_CASE("no level reads a byte outside the voxel array (guard pages after and before it)") {
    install_fault_reporter();
    struct Shape {
        const char *what;
        uint32_t dims[3];
    };
    const Shape shapes[] = {{"1x1x1", {1, 1, 1}},   {"2x1x1", {2, 1, 1}}, {"1x7x1", {1, 7, 1}},   {"7x1x1", {7, 1, 1}},
                            {"1x1x7", {1, 1, 7}},   {"5x3x2", {5, 3, 2}}, {"17x9x4", {17, 9, 4}}};
    uint64_t volumes = 0;
    for (const Shape &shape : shapes)
        for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16})
            for (bool strided : {false, true})
                for (Guard guard : {Guard::after_last_voxel, Guard::before_first_voxel}) {
                    const std::string volume = std::string(shape.what) + " " + hso_tools::voxel_type_name(type) +
                                               (strided ? ", strided" : ", packed") +
                                               (guard == Guard::after_last_voxel ? ", guard page after the last voxel"
                                                                                 : ", guard page before the first voxel");
                    set_case(volume + " | engine creation (octree build)");
                    const GuardedVolume g = guarded_volume(type, shape.dims, strided, guard);
                    const EngineSet set = level_set(g.desc);
                    ++volumes;
                    const Range r = type_range(type);
                    const float lo = float(r.lo), hi = float(r.hi);
                    const std::vector<Shot> shots = corner_shots(shape.dims);
                    bool visible = false;
                    for (int tf = 0; tf < 3; ++tf) {
                        set_case(volume + " | transfer function (distance map build)");
                        // tf 2: a label table (nearest voxel, indicator gradients at p +- 1).
                        set.table(tf == 2 ? label_table(256, 7)
                                          : (tf ? band_table(lo, hi, lo + 0.5f * (hi - lo), hi, 0.8f) : ramp_table(lo, hi, 0.7f)));
                        for (size_t s = 0; s < shots.size(); ++s)
                            for (const Variant &var : variants_for_shot(s))
                                for (int shade = 0; shade < 2; ++shade) {
                                    const std::string label = volume + (tf == 2 ? " | labels" : (tf ? " | band" : " | ramp")) + " | " +
                                                              shots[s].what + " | " + variant_label(var) +
                                                              (shade ? " | phong" : " | unshaded");
                                    set_case(label);
                                    hso_render_desc rd = with_variant(hso_render_desc{}, var);
                                    rd.camera = shots[s].camera;
                                    rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
                                    rd.jitter = s % 2;
                                    visible = compare(set, label, rd, 20, 18, HSO_FORMAT_RGBA32F) || visible;
                                }
                    }
                    CHECK_MESSAGE(visible, volume << ": nothing was visible");
                }
    set_case("(after the last case)");
    MESSAGE(volumes << " guarded volumes rendered at " << available_simd_levels().size() << " levels, "
                    << tally().renders << " renders");
}
