// Every SIMD level this CPU has renders what the scalar level renders, bit for bit (RGBA32F and
// RGBA8), with every hso_render_stats counter but nanoseconds equal (the contract in hso.h,
// hso_simd): for every accelerator x leap mode x resume policy, shading off and on, jitter off
// and on, 1, 2 and 3 workers, uint8 / uint16 / int16 voxels over each type's whole range
// (negative int16, uint16 above 32767: a lane that sign-extends the wrong half of a voxel pair
// changes the image), volumes with row and slice strides whose padding holds garbage, odd,
// prime and degenerate dims (1x1x1, 2x2x2, 1xNx1, Nx1x1, 1x1xN), anisotropic spacing, the
// small shared datasets, cameras inside the volume and grazing its faces, orthographic and
// perspective, steps 0.1 .. 4, termination 1 and 0.5, and a transfer-function change between
// renders. Public API only; images of 24 .. 48 pixels keep it quick under the sanitizers.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "common/core/volume.h"
#include "simd/level_compare.h"
#include "support/data_skip.h"

using namespace hso_levels;

namespace {

// ------------------------------------------------------------------------------------------
// Volumes and transfer functions
// ------------------------------------------------------------------------------------------

// A smooth ball from the type's minimum (outside) to its maximum (centre), with one voxel in
// five replaced by noise over the whole range: neighbouring voxels (the pairs the SIMD kernels
// load together) differ by up to the full range, both halves of a 16-bit pair take values with
// the top bit set, and int16 is mostly negative.
Volume full_range_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, uint32_t seed = 1) {
    const Range r = type_range(type);
    return make_volume(type, nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const uint32_t h = hash3(x, y, z, seed);
        if (h % 5 == 0) return r.lo + int32_t((h >> 8) % uint32_t(r.hi - r.lo + 1));
        const double cx = 0.5 * (nx - 1), cy = 0.5 * (ny - 1), cz = 0.5 * (nz - 1);
        const double d = std::sqrt((x - cx) * (x - cx) / (cx * cx + 1) + (y - cy) * (y - cy) / (cy * cy + 1) +
                                   (z - cz) * (z - cz) / (cz * cz + 1));
        const double f = d < 1.0 ? 1.0 - d : 0.0;
        return r.lo + int32_t(std::lround(f * double(r.hi - r.lo)));
    });
}

// Translucent over the whole range (a misread voxel moves the colour), and an opaque band in
// the top 45% (leaps, early termination).
Table ramp_for(hso_voxel_type type) {
    const Range r = type_range(type);
    return ramp_table(float(r.lo), float(r.hi), 0.6f);
}
Table band_for(hso_voxel_type type) {
    const Range r = type_range(type);
    const float span = float(r.hi) - float(r.lo);
    return band_table(float(r.lo), float(r.hi), float(r.lo) + 0.55f * span, float(r.hi), 0.9f);
}

// ------------------------------------------------------------------------------------------
// Cameras
// ------------------------------------------------------------------------------------------

struct Shot {
    std::string what;
    hso_camera camera;
    uint32_t w, h;
};

void centre_of(const Volume &v, double c[3]) {
    for (int a = 0; a < 3; ++a) c[a] = 0.5 * (v.dims[a] - 1) * v.spacing[a];
}

// Orthographic along +axis, 32 x 32 rays one voxel apart (in the up axis's spacing), centred
// at index 15 on the other two axes: the ray origins run over the half-integers -0.5 .. 30.5,
// so the outermost rays travel exactly in the volume's faces at -0.5 (and at dims - 0.5 for
// dims up to 31), and along its edges.
Shot grazing_ortho(const Volume &v, int axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const double s = v.spacing[w];
    double eye[3], target[3], up[3] = {0, 0, 0};
    eye[axis] = -4.0 * v.dims[axis] * v.spacing[axis] - 2.0;
    target[axis] = 0.5 * (v.dims[axis] - 1) * v.spacing[axis];
    eye[u] = target[u] = 15.0 * s;
    eye[w] = target[w] = 15.0 * s;
    up[w] = 1.0;
    return {"ortho grazing faces along axis " + std::to_string(axis), look(true, eye, target, up, 32.0 * s), 32, 32};
}

// Perspective from outside the x faces, in the plane y = -0.5 (the low y face), looking along
// +x at a point in that plane: with an odd image height the middle row's rays run exactly
// in the face.
Shot grazing_perspective(const Volume &v) {
    const double y = -0.5 * v.spacing[1];
    const double eye[3] = {-2.0 * v.dims[0] * v.spacing[0] - 3.0, y, 0.5 * (v.dims[2] - 1) * v.spacing[2]};
    const double target[3] = {0.5 * (v.dims[0] - 1) * v.spacing[0], y, eye[2]};
    const double up[3] = {0, 1, 0};
    return {"perspective grazing the y face", look(false, eye, target, up, 40.0), 33, 33};
}

// At the centre of the volume, wide, looking down -x (rays run both ways along every axis).
Shot inside_centre(const Volume &v) {
    double c[3];
    centre_of(v, c);
    const double target[3] = {c[0] - 1.0, c[1] + 0.5, c[2] + 0.25}, up[3] = {0, 0, 1};
    return {"inside, at the centre", look(false, c, target, up, 110.0), 32, 32};
}

std::vector<Shot> camera_set(const Volume &v, uint32_t n = 32) {
    std::vector<Shot> s;
    s.push_back({"default camera", hso_camera{}, n, n});
    s.push_back({"oblique perspective", orbit(v, 33, 21, 1.4, false), n, n});
    s.push_back({"oblique ortho from below", orbit(v, 200, -40, 1.2, true), n, n});
    s.push_back({"close wide perspective", orbit(v, 120, 10, 0.6, false, 100), n, n});
    s.push_back({"inside, off centre", orbit(v, 300, 30, 0.1, false, 120), n, n});
    s.push_back(inside_centre(v));
    for (int axis = 0; axis < 3; ++axis) s.push_back(grazing_ortho(v, axis));
    s.push_back(grazing_perspective(v));
    return s;
}

hso_render_desc desc_for(const hso_camera &c, bool shade, bool jitter, float step = 0.0f) {
    hso_render_desc rd{};
    rd.camera = c;
    rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    rd.jitter = jitter ? 1 : 0;
    rd.step = step;
    return rd;
}

std::string flags(bool shade, bool jitter) {
    return std::string(shade ? "phong" : "unshaded") + (jitter ? ", jitter" : "");
}

const hso_pixel_format kFormats[] = {HSO_FORMAT_RGBA32F, HSO_FORMAT_RGBA8};

// A note, once, when this CPU has no level besides scalar: then nothing here can differ.
void note_levels(const EngineSet &set) {
    static bool noted = false;
    if (noted) return;
    noted = true;
    std::string names;
    for (const Candidate &c : set.candidates) names += " " + c.name;
    if (set.candidates.empty())
        MESSAGE("this CPU has only the scalar level: no other level to compare with it");
    else
        MESSAGE("levels compared with scalar:" << names);
}

// ------------------------------------------------------------------------------------------
// Volumes with strides: the same voxels with padding after every row and / or slice
// ------------------------------------------------------------------------------------------

struct Strided {
    std::vector<uint16_t> storage;  // 2-byte aligned for 16-bit voxels
    size_t row = 0, slice = 0;      // bytes
};

// garbage 0: every padding byte 0xFF (the type's maximum, or -1: as visible as a voxel can
// be if it were read); 1: a hash of the byte's offset.
Strided strided_copy(const Volume &v, size_t row_pad_voxels, size_t slice_pad_voxels, int garbage) {
    const size_t vb = v.voxel_bytes();
    Strided s;
    s.row = (v.dims[0] + row_pad_voxels) * vb;
    s.slice = v.dims[1] * s.row + slice_pad_voxels * vb;
    const size_t bytes = v.dims[2] * s.slice;
    s.storage.assign((bytes + 1) / 2, 0);
    unsigned char *out = reinterpret_cast<unsigned char *>(s.storage.data());
    for (size_t i = 0; i < bytes; ++i) out[i] = garbage == 0 ? 0xFF : (unsigned char)(hash3(uint32_t(i), 7, 3, 11) >> 5);
    const unsigned char *in = reinterpret_cast<const unsigned char *>(v.data());
    for (uint32_t z = 0; z < v.dims[2]; ++z)
        for (uint32_t y = 0; y < v.dims[1]; ++y)
            std::memcpy(out + z * s.slice + y * s.row, in + (size_t(z) * v.dims[1] + y) * v.dims[0] * vb, v.dims[0] * vb);
    return s;
}

hso_engine_desc strided_desc(const Volume &v, const Strided &s, bool row, bool slice) {
    hso_engine_desc d = engine_desc(v, 2, true);
    d.volume.voxels = s.storage.data();
    d.volume.row_stride = s.row;
    // Without a row stride the rows are packed; the slice stride still skips each slice's tail.
    d.volume.slice_stride = slice ? s.slice : 0;
    if (!row) d.volume.row_stride = 0;
    return d;
}

}  // namespace

// ==========================================================================================

TEST_CASE("every accelerator x leap x resume x shading x jitter x format, uint8 / uint16 / int16 over the whole range") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16}) {
        const Volume v = full_range_volume(type, 29, 23, 19, 3);
        const EngineSet set = level_set(engine_desc(v, 2, true));
        note_levels(set);
        bool visible = false;
        for (int tf = 0; tf < 2; ++tf) {
            set.table(tf ? band_for(type) : ramp_for(type));
            const Shot shot = tf ? inside_centre(v) : Shot{"oblique perspective", orbit(v, 33, 21, 1.4, false), 24, 24};
            for (const Variant &var : every_variant())
                for (int shade = 0; shade < 2; ++shade)
                    for (int jitter = 0; jitter < 2; ++jitter)
                        for (hso_pixel_format format : kFormats) {
                            const std::string label = std::string(hso_tools::voxel_type_name(type)) + (tf ? " band" : " ramp") + " | " +
                                                      shot.what + " | " + variant_label(var) + " | " +
                                                      flags(shade, jitter);
                            visible = compare(set, label, with_variant(desc_for(shot.camera, shade, jitter), var),
                                              shot.w, shot.h, format) ||
                                      visible;
                        }
        }
        CHECK_MESSAGE(visible, hso_tools::voxel_type_name(type) << ": nothing was visible");
    }
}

TEST_CASE("1, 2 and 3 workers at every level equal one scalar worker") {
    const Volume v = full_range_volume(HSO_VOXEL_UINT16, 37, 31, 23, 5);
    hso_engine_desc desc = engine_desc(v, 1, true);
    EngineSet set;
    set.reference_name = "scalar, 1 worker";
    set.reference = make_engine(desc, HSO_SIMD_SCALAR);
    for (hso_simd level : available_simd_levels())
        for (uint32_t workers = 1; workers <= 3; ++workers) {
            if (level == HSO_SIMD_SCALAR && workers == 1) continue;
            desc.worker_count = workers;
            set.candidates.push_back({std::string(simd_level_name(level)) + ", " + std::to_string(workers) + " workers",
                                      make_engine(desc, level)});
        }
    set.table(ramp_for(v.type));
    // 45 x 38 pixels: 3 x 3 tiles of 16, the last ones partial, so the workers share them.
    const hso_camera cams[] = {orbit(v, 35, 25, 1.3, false), orbit(v, 250, -30, 0.15, false, 110)};
    const std::vector<Variant> variants = every_variant();
    for (size_t i = 0; i < variants.size(); ++i)
        for (int c = 0; c < 2; ++c) {
            const bool shade = (i + c) % 2 == 0, jitter = c == 1;
            compare(set, std::string("uint16 | camera ") + std::to_string(c) + " | " + variant_label(variants[i]) + " | " +
                             flags(shade, jitter),
                    with_variant(desc_for(cams[c], shade, jitter), variants[i]), 45, 38, kFormats[i % 2]);
        }
}

TEST_CASE("row and slice strides: padding full of garbage changes nothing at any level") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16}) {
        const Volume v = full_range_volume(type, 19, 13, 7, 9);
        // The reference reads the packed voxels; every candidate reads a padded copy.
        EngineSet set;
        set.reference_name = "scalar, packed";
        set.reference = make_engine(engine_desc(v, 2, true), HSO_SIMD_SCALAR);
        struct Layout {
            const char *what;
            size_t row_pad, slice_pad;
            bool row, slice;
            int garbage;
        };
        const Layout layouts[] = {
            {"row + slice strides, 0xFF padding", 3, 5, true, true, 0},
            {"row + slice strides, noise padding", 1, 2, true, true, 1},
            {"row stride only", 5, 0, true, false, 1},
            {"slice stride only", 0, 7, false, true, 0},
        };
        std::vector<Strided> copies;
        copies.reserve(sizeof layouts / sizeof layouts[0]);
        for (const Layout &l : layouts) copies.push_back(strided_copy(v, l.row_pad, l.slice_pad, l.garbage));
        for (hso_simd level : available_simd_levels())
            for (size_t i = 0; i < copies.size(); ++i)
                set.candidates.push_back({std::string(simd_level_name(level)) + ", " + layouts[i].what,
                                          make_engine(strided_desc(v, copies[i], layouts[i].row, layouts[i].slice), level)});
        const std::vector<Shot> shots = {Shot{"oblique perspective", orbit(v, 33, 21, 1.4, false), 24, 24},
                                         inside_centre(v), grazing_ortho(v, 0), grazing_ortho(v, 1)};
        const std::vector<Variant> variants = every_variant();
        bool visible = false;
        for (int tf = 0; tf < 2; ++tf) {
            set.table(tf ? band_for(type) : ramp_for(type));
            for (size_t s = 0; s < shots.size(); ++s)
                for (size_t i = 0; i < variants.size(); ++i) {
                    const bool shade = (i + s) % 2 == 1, jitter = (i / 2 + tf) % 2 == 1;
                    visible = compare(set,
                                      std::string(hso_tools::voxel_type_name(type)) + (tf ? " band" : " ramp") + " | " + shots[s].what +
                                          " | " + variant_label(variants[i]) + " | " + flags(shade, jitter),
                                      with_variant(desc_for(shots[s].camera, shade, jitter), variants[i]), shots[s].w,
                                      shots[s].h, kFormats[(i + tf) % 2]) ||
                              visible;
                }
        }
        CHECK_MESSAGE(visible, hso_tools::voxel_type_name(type) << ": nothing was visible");
    }
}

TEST_CASE("shapes: 1x1x1, 2x2x2, 1xNx1, Nx1x1, 1x1xN, odd and prime dims, anisotropic spacing") {
    struct Shape {
        const char *what;
        uint32_t dims[3];
        float spacing[3];
        hso_voxel_type type;
    };
    const Shape shapes[] = {
        {"1x1x1", {1, 1, 1}, {1, 1, 1}, HSO_VOXEL_UINT8},
        {"2x2x2", {2, 2, 2}, {1, 1, 1}, HSO_VOXEL_INT16},
        {"1x23x1 (rows of one voxel)", {1, 23, 1}, {1, 1, 1}, HSO_VOXEL_UINT16},
        {"23x1x1", {23, 1, 1}, {1, 1, 1}, HSO_VOXEL_INT16},
        {"1x1x23", {1, 1, 23}, {1, 1, 1}, HSO_VOXEL_UINT8},
        {"2x17x3", {2, 17, 3}, {1, 1, 1}, HSO_VOXEL_UINT16},
        {"13x7x11", {13, 7, 11}, {1, 1, 1}, HSO_VOXEL_UINT8},
        {"31x17x5", {31, 17, 5}, {1, 1, 1}, HSO_VOXEL_INT16},
        {"17x19x13, spacing 1 : 0.3 : 2", {17, 19, 13}, {1.0f, 0.3f, 2.0f}, HSO_VOXEL_UINT16},
        {"9x11x6, spacing 0.5 : 1 : 2.5", {9, 11, 6}, {0.5f, 1.0f, 2.5f}, HSO_VOXEL_UINT8},
    };
    const std::vector<Variant> variants = every_variant();
    for (const Shape &sh : shapes) {
        Volume v = full_range_volume(sh.type, sh.dims[0], sh.dims[1], sh.dims[2], 13);
        if (v.dims[0] * v.dims[1] * v.dims[2] <= 8) {  // too few voxels for the ball: a gradient of values
            const Range r = type_range(sh.type);
            v = make_volume(sh.type, sh.dims[0], sh.dims[1], sh.dims[2], [&](uint32_t x, uint32_t y, uint32_t z) {
                return r.hi - int32_t((x + 2 * y + 4 * z) * uint32_t(r.hi - r.lo) / 9);
            });
        }
        for (int a = 0; a < 3; ++a) v.spacing[a] = sh.spacing[a];
        const EngineSet set = level_set(engine_desc(v, 2, true));
        const std::vector<Shot> shots = camera_set(v, 24);
        bool visible = false;
        for (int tf = 0; tf < 2; ++tf) {
            set.table(tf ? band_for(sh.type) : ramp_for(sh.type));
            for (size_t s = 0; s < shots.size(); ++s)
                for (size_t i = 0; i < variants.size(); ++i) {
                    // Each camera sees every variant; shading, jitter and format take turns.
                    const bool shade = (i + s + tf) % 2 == 0, jitter = (i / 2 + s) % 2 == 0;
                    visible = compare(set,
                                      std::string(sh.what) + " " + hso_tools::voxel_type_name(sh.type) + (tf ? " band" : " ramp") +
                                          " | " + shots[s].what + " | " + variant_label(variants[i]) + " | " +
                                          flags(shade, jitter),
                                      with_variant(desc_for(shots[s].camera, shade, jitter), variants[i]), shots[s].w,
                                      shots[s].h, kFormats[(i / 4 + s) % 2]) ||
                              visible;
                }
        }
        CHECK_MESSAGE(visible, sh.what << ": nothing was visible");
    }
}

TEST_CASE("steps 0.1, 0.5, 1 and 4, termination 1, 0.5 and the default") {
    const Volume v = full_range_volume(HSO_VOXEL_UINT8, 27, 25, 21, 17);
    const EngineSet set = level_set(engine_desc(v, 2, true));
    const std::vector<Variant> variants = every_variant();
    const Shot shots[] = {{"oblique perspective", orbit(v, 140, 25, 1.3, false), 24, 24}, inside_centre(v),
                          grazing_ortho(v, 2)};
    for (int tf = 0; tf < 2; ++tf) {
        set.table(tf ? band_for(v.type) : ramp_for(v.type));
        for (float step : {0.1f, 0.5f, 1.0f, 4.0f})
            for (float termination : {1.0f, 0.5f, 0.0f})
                for (size_t i = 0; i < variants.size(); ++i) {
                    // The fine step is the costly one: it sees every other variant.
                    if (step < 0.2f && i % 2 == 1) continue;
                    const Shot &shot = shots[(i + tf) % 3];
                    const bool shade = i % 2 == 0, jitter = (i / 2) % 2 == 1;
                    hso_render_desc rd = with_variant(desc_for(shot.camera, shade, jitter, step), variants[i]);
                    rd.termination_opacity = termination;
                    char what[96];
                    std::snprintf(what, sizeof what, "step %g, termination %g", double(step), double(termination));
                    compare(set,
                            std::string(what) + (tf ? " band" : " ramp") + " | " + shot.what + " | " +
                                variant_label(variants[i]) + " | " + flags(shade, jitter),
                            rd, shot.w, shot.h, kFormats[(i / 4) % 2]);
                }
    }
}

TEST_CASE("a transfer-function change between renders, and back") {
    const Volume v = full_range_volume(HSO_VOXEL_INT16, 33, 27, 21, 21);
    const EngineSet set = level_set(engine_desc(v, 2, true));
    const hso_camera camera = orbit(v, 60, 35, 1.3, false);
    const std::vector<Variant> variants = every_variant();
    const Table tables[] = {ramp_for(v.type), band_for(v.type), ramp_for(v.type)};
    std::vector<Frame> first;  // the reference's frames under the first table
    bool changed = false;      // the second table gives another image (so the change is tested)
    for (int round = 0; round < 3; ++round) {
        set.table(tables[round]);  // also rebuilds the distance map
        for (size_t i = 0; i < variants.size(); ++i) {
            const bool shade = i % 2 == 1;
            const hso_render_desc rd = with_variant(desc_for(camera, shade, false), variants[i]);
            const std::string label = "round " + std::to_string(round) + " | " + variant_label(variants[i]) + " | " +
                                      flags(shade, false);
            compare(set, label, rd, 24, 24, HSO_FORMAT_RGBA32F);
            // Back to the first table, every level renders the first round's image again.
            const Frame ref = render_frame(*set.reference, rd, 24, 24, HSO_FORMAT_RGBA32F);
            if (round == 0) first.push_back(ref);
            if (round == 1) changed = changed || ref.bytes != first[i].bytes;
            if (round == 2) {
                require_same(first[i], ref, label + " | scalar vs scalar before the change", 24, HSO_FORMAT_RGBA32F);
                for (const Candidate &c : set.candidates)
                    require_same(first[i], render_frame(*c.engine, rd, 24, 24, HSO_FORMAT_RGBA32F),
                                 label + " | " + c.name + " vs scalar before the change", 24, HSO_FORMAT_RGBA32F);
            }
        }
    }
    CHECK_MESSAGE(changed, "the second transfer function rendered the same images as the first");
}

TEST_CASE("the small shared datasets: tooth and hydrogen atom") {
    struct Case {
        const char *file;
        float translucent_lo, translucent_hi, iso_lo;
    };
    // Backgrounds from MANIFEST.md: tooth sits at 74-79, hydrogen near 0.
    for (const Case &c : {Case{"tooth_103x94x161_uint8.raw.gz", 100, 255, 130},
                          Case{"hydrogen_atom_128x128x128_uint8.raw.gz", 8, 80, 30}}) {
        if (!have_dataset(c.file)) {
            hso_test::skip_for_missing_data("dataset missing, skipped: " + std::string(c.file));
            continue;
        }
        const Volume v = load_dataset(c.file);
        const EngineSet set = level_set(engine_desc(v, 2, true));
        const std::vector<Variant> variants = every_variant();
        const Shot shots[] = {{"default camera", hso_camera{}, 40, 40},
                              {"inside", orbit(v, 30, -15, 0.15, false, 90), 32, 32},
                              {"oblique ortho", orbit(v, 45, 35, 1.6, true), 32, 32}};
        bool visible = false;
        for (int tf = 0; tf < 2; ++tf) {
            set.table(tf ? band_table(0, 255, c.iso_lo, 255, 1.0f) : ramp_table(c.translucent_lo, c.translucent_hi, 0.3f));
            for (size_t i = 0; i < variants.size(); ++i) {
                const Shot &shot = shots[(i + tf) % 3];
                const bool shade = (i + tf) % 2 == 1, jitter = (i / 3) % 2 == 1;
                visible = compare(set,
                                  std::string(c.file) + (tf ? " iso" : " translucent") + " | " + shot.what + " | " +
                                      variant_label(variants[i]) + " | " + flags(shade, jitter),
                                  with_variant(desc_for(shot.camera, shade, jitter), variants[i]), shot.w, shot.h,
                                  kFormats[i % 2]) ||
                          visible;
            }
        }
        CHECK_MESSAGE(visible, c.file << ": nothing was visible");
    }
}

// float32 voxels: read one at a time at every level (no pairs), blended in IEEE arithmetic, NaN
// and +-inf classified at the table's ends (hso.h, FLOAT VOXELS). Smooth negative-to-positive
// data with one voxel in five replaced by noise, NaN, +inf or -inf, and values whose blend
// overflows (+-3e38): every level must give the scalar level's bits and counters, pre-integrated
// too.
TEST_CASE("float32 with NaN, +-inf, negative and huge values: every accelerator x shading x jitter x format") {
    for (int huge = 0; huge < 2; ++huge) {
        CAPTURE(huge);
        const float scale = huge ? 3e38f : 2.5f;
        const Volume v = make_float_volume(29, 23, 19, [=](uint32_t x, uint32_t y, uint32_t z) -> float {
            const uint32_t h = hash3(x, y, z, 9);
            if (h % 5 == 0) {
                switch ((h >> 8) % 6) {
                    case 0: return NAN;
                    case 1: return INFINITY;
                    case 2: return -INFINITY;
                    default: return float(scale * (double((h >> 12) % 2001) / 1000.0 - 1.0));
                }
            }
            const double d = std::sqrt((x - 14.0) * (x - 14.0) + (y - 11.0) * (y - 11.0) + (z - 9.0) * (z - 9.0)) / 11.0;
            return float(scale * (1.0 - 2.0 * (d < 1.0 ? d : 1.0)));
        });
        hso_engine_desc d = engine_desc(v, 2, true);
        d.preintegration = 1;
        const EngineSet set = level_set(d);
        note_levels(set);
        const float wlo = huge ? -1.5e38f : -2.5f, whi = huge ? 1.5e38f : 2.5f;
        bool visible = false;
        for (int tf = 0; tf < 3; ++tf) {
            Table t = tf == 0 ? ramp_table(wlo, whi, 0.6f) : band_table(wlo, whi, 0.0f, whi, 0.9f);
            if (tf == 2) t.rgba[3] = 0.5f;  // the first entry visible: NaN and -inf samples show
            set.table(t);
            const Shot shot = tf == 1 ? inside_centre(v) : Shot{"oblique perspective", orbit(v, 33, 21, 1.4, false), 24, 24};
            for (const Variant &var : every_variant())
                for (int shade = 0; shade < 2; ++shade)
                    for (int jitter = 0; jitter < 2; ++jitter)
                        for (int pre = 0; pre < 2; ++pre) {
                            hso_render_desc rd = with_variant(desc_for(shot.camera, shade, jitter), var);
                            rd.preintegrate = uint32_t(pre);
                            const std::string label = std::string("float32 tf ") + std::to_string(tf) + " | " + shot.what + " | " +
                                                      variant_label(var) + " | " + flags(shade, jitter) + (pre ? ", pre-integrated" : "");
                            visible = compare(set, label, rd, shot.w, shot.h, kFormats[(shade + jitter + pre) % 2]) || visible;
                        }
        }
        CHECK_MESSAGE(visible, "float32: nothing was visible");
    }
}

// Pre-integration: at the SIMD levels the octree and distance-map traversals hand each run to
// the batch across rays (integrate_batch_segments.h), where each lane walks its own ray's
// segments; the scalar level walks them along the ray. A translucent ramp (long runs that meet,
// the kept back scalar carried from one run, and one batch, to the next), an opaque band (rays
// terminated at a segment's front point, often the skipped point before a run), a thin shell
// (short runs, segments reaching in from skipped points) and termination at 0.5: every level
// must give the scalar level's bits and counters, shaded or not, for every voxel type.
TEST_CASE("pre-integrated: every accelerator x leap x resume x shading, uint8 / uint16 / int16, runs that meet and terminate") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16}) {
        const Volume v = full_range_volume(type, 29, 23, 19, 11);
        hso_engine_desc d = engine_desc(v, 2, true);
        d.preintegration = 1;
        const EngineSet set = level_set(d);
        const Range r = type_range(type);
        const float lo = float(r.lo), span = float(r.hi) - float(r.lo);
        const std::vector<Variant> variants = every_variant();
        const Shot shots[] = {{"oblique perspective", orbit(v, 33, 21, 1.4, false), 24, 24}, inside_centre(v),
                              grazing_ortho(v, 1)};
        bool visible = false;
        for (int tf = 0; tf < 4; ++tf) {
            const char *names[] = {"ramp", "band", "thin shell", "ramp, termination 0.5"};
            set.table(tf == 1 ? band_for(type)
                      : tf == 2 ? band_table(lo, float(r.hi), lo + 0.42f * span, lo + 0.47f * span, 0.8f)
                                : ramp_for(type));
            for (size_t i = 0; i < variants.size(); ++i)
                for (int shade = 0; shade < 2; ++shade) {
                    const Shot &shot = shots[(i + size_t(tf)) % 3];
                    const bool jitter = (i + size_t(shade)) % 2 == 1;
                    hso_render_desc rd = with_variant(desc_for(shot.camera, shade, jitter, tf == 2 ? 0.7f : 0.0f), variants[i]);
                    rd.preintegrate = 1;
                    if (tf == 3) rd.termination_opacity = 0.5f;
                    visible = compare(set,
                                      std::string(hso_tools::voxel_type_name(type)) + " | pre-integrated " + names[tf] +
                                          " | " + shot.what + " | " + variant_label(variants[i]) + " | " + flags(shade, jitter),
                                      rd, shot.w, shot.h, kFormats[(i + size_t(tf)) % 2]) ||
                              visible;
                }
        }
        CHECK_MESSAGE(visible, hso_tools::voxel_type_name(type) << ": nothing was visible");
    }
}

TEST_CASE("tally of the level comparisons") {
    const Tally &t = tally();
    MESSAGE(t.comparisons << " renders compared with a scalar render (" << t.renders << " renders, " << t.visible
                          << " reference images show something)");
    if (available_simd_levels().size() > 1) CHECK(t.comparisons > 0);
}

TEST_CASE("projections and clipping: every accelerator x leap x resume x jitter, uint8 / uint16 / int16") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16}) {
        const Volume v = full_range_volume(type, 29, 23, 19, 9);
        const EngineSet set = level_set(engine_desc(v, 2, true));
        set.table(ramp_for(type));
        const std::vector<Variant> variants = every_variant();
        const std::vector<Shot> shots = camera_set(v, 20);
        bool visible = false;
        for (int mode = 0; mode < 4; ++mode)  // MIP, MinIP, composite clipped, MIP clipped
            for (size_t i = 0; i < variants.size(); ++i) {
                const Shot &shot = shots[(i + size_t(mode)) % shots.size()];
                const bool jitter = i % 2 == 1;
                hso_render_desc rd = with_variant(desc_for(shot.camera, mode == 2 && i % 3 == 0, jitter, 0.7f), variants[i]);
                rd.mode = mode == 1 ? HSO_MODE_MINIP : (mode == 2 ? HSO_MODE_COMPOSITE : HSO_MODE_MIP);
                if (mode >= 2) {
                    rd.clip_plane_count = 1;
                    const float plane[4] = {0.6f, -0.5f, 0.62f, -0.4f * float(v.dims[0])};
                    for (int c = 0; c < 4; ++c) rd.clip_planes[0][c] = plane[c];
                    rd.crop = 1;
                    const uint32_t box[6] = {2, v.dims[0] - 1, 0, v.dims[1] - 4, 3, v.dims[2] - 2};
                    for (int c = 0; c < 6; ++c) rd.crop_box[c] = box[c];
                }
                const char *names[] = {"MIP", "MinIP", "composite, clipped", "MIP, clipped"};
                visible = compare(set,
                                  std::string(hso_tools::voxel_type_name(type)) + " | " + names[mode] + " | " + shot.what +
                                      " | " + variant_label(variants[i]) + " | " + flags(false, jitter),
                                  rd, shot.w, shot.h, kFormats[i % 2]) ||
                          visible;
            }
        CHECK_MESSAGE(visible, hso_tools::voxel_type_name(type) << ": nothing was visible");
    }
}

// Label tables (hso.h LABEL MAPS): the lanes' nearest-voxel indices and the per-lane label
// classification, shading (indicator gradients) and compositing against the scalar reference,
// in every voxel type, with values beyond the table, clipped too.
TEST_CASE("label maps: every accelerator x leap x resume x shading x jitter, uint8 / uint16 / int16 / float32, clipped") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32}) {
        const Volume v = label_volume(type, 29, 23, 19, 4);
        const EngineSet set = level_set(engine_desc(v, 2, true));
        const std::vector<Variant> variants = every_variant();
        const std::vector<Shot> shots = camera_set(v, 24);
        bool visible = false;
        for (int tf = 0; tf < 2; ++tf) {
            set.table(label_table(tf == 0 ? 8 : 256, 3));
            for (size_t i = 0; i < variants.size(); ++i)
                for (int shade = 0; shade < 2; ++shade) {
                    const Shot &shot = shots[(i + size_t(shade) + size_t(tf)) % shots.size()];
                    const bool jitter = (i + size_t(tf)) % 2 == 1, clipped = i % 3 == 2;
                    hso_render_desc rd = with_variant(desc_for(shot.camera, shade, jitter, tf ? 0.7f : 0.0f), variants[i]);
                    if (clipped) {
                        rd.clip_plane_count = 1;
                        const float plane[4] = {0.6f, -0.5f, 0.62f, -0.4f * float(v.dims[0])};
                        for (int c = 0; c < 4; ++c) rd.clip_planes[0][c] = plane[c];
                    }
                    visible = compare(set,
                                      std::string(hso_tools::voxel_type_name(type)) + " | labels " + std::to_string(tf) +
                                          " | " + shot.what + " | " + variant_label(variants[i]) + " | " +
                                          flags(shade, jitter) + (clipped ? ", clipped" : ""),
                                      rd, shot.w, shot.h, kFormats[(i + size_t(shade)) % 2]) ||
                              visible;
                }
        }
        CHECK_MESSAGE(visible, hso_tools::voxel_type_name(type) << ": nothing was visible");
    }
}
