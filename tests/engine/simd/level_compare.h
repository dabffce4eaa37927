// The check of the SIMD levels' contract (hso.h, hso_simd): a render on a reference engine and
// the same render on candidate engines must give the same image, byte for byte (RGBA32F or
// RGBA8), and the same value in every hso_render_stats counter but nanoseconds. The reference
// is a scalar engine; candidates are the other levels, and where a test also varies the
// worker count or the voxels' memory layout, scalar engines too. Used by simd_levels_test.cpp
// and voxel_bounds_test.cpp.
#pragma once

#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace hso_levels {

using namespace hso_test;

// An engine at `level` (which must be available), refused loudly otherwise.
inline std::unique_ptr<Engine> make_engine(hso_engine_desc desc, hso_simd level) {
    desc.simd = level;
    auto engine = std::make_unique<Engine>(desc);
    REQUIRE_MESSAGE(engine->status() == HSO_OK, simd_level_name(level) << ": " << hso_status_string(engine->status()));
    hso_engine_info info;
    REQUIRE(hso_engine_get_info(engine->get(), &info) == HSO_OK);
    REQUIRE(info.simd == level);
    return engine;
}

struct Candidate {
    std::string name;
    std::unique_ptr<Engine> engine;
};

// The reference engine and the engines that must render exactly what it renders.
struct EngineSet {
    std::string reference_name = "scalar";
    std::unique_ptr<Engine> reference;
    std::vector<Candidate> candidates;

    void table(const Table &t) const {
        set_table(*reference, t);
        for (const Candidate &c : candidates) set_table(*c.engine, t);
    }
};

// A scalar reference and one candidate per other level this CPU has, all built from `desc`.
// Without any other level the set has no candidates and its comparisons check nothing, which
// the suites report (a scalar-only machine has no level to hold to the contract).
inline EngineSet level_set(const hso_engine_desc &desc) {
    EngineSet set;
    set.reference = make_engine(desc, HSO_SIMD_SCALAR);
    for (hso_simd level : available_simd_levels())
        if (level != HSO_SIMD_SCALAR) set.candidates.push_back({simd_level_name(level), make_engine(desc, level)});
    return set;
}

// NONE, then every accelerator x leap mode x resume policy (test_support's list).
inline std::vector<Variant> every_variant() {
    std::vector<Variant> v = {{HSO_ACCEL_NONE, HSO_LEAP_EXACT, HSO_RESUME_UP_ONE}};
    for (const Variant &a : accelerated_variants(true)) v.push_back(a);
    return v;
}

inline std::string variant_label(const Variant &v) { return v.accel == HSO_ACCEL_NONE ? "none" : v.name(); }

inline hso_render_desc with_variant(hso_render_desc rd, const Variant &v) {
    rd.accelerator = v.accel;
    rd.leap = v.leap;
    rd.resume = v.resume;
    return rd;
}

// What the suites ran, for their closing messages.
struct Tally {
    uint64_t comparisons = 0;  // candidate renders compared with a reference render
    uint64_t renders = 0;
    uint64_t visible = 0;      // reference renders that show something
};
inline Tally &tally() {
    static Tally t;
    return t;
}

struct Frame {
    std::vector<unsigned char> bytes;
    hso_render_stats stats{};
};

inline size_t pixel_bytes(hso_pixel_format format) { return format == HSO_FORMAT_RGBA32F ? 16 : 4; }

// Renders into a buffer pre-filled with 0xCD, so an unwritten pixel differs from a written one.
inline Frame render_frame(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h, hso_pixel_format format) {
    Frame f;
    f.bytes.assign(size_t(w) * h * pixel_bytes(format), 0xCD);
    std::vector<float> aligned;  // RGBA32F wants 4-byte alignment; vector<unsigned char> need not give it
    hso_image image{};
    if (format == HSO_FORMAT_RGBA32F) {
        aligned.assign(size_t(w) * h * 4, 0.0f);
        std::memset(aligned.data(), 0xCD, aligned.size() * sizeof(float));
        image.pixels = aligned.data();
    } else {
        image.pixels = f.bytes.data();
    }
    image.width = w;
    image.height = h;
    image.format = format;
    const hso_status s = hso_render(e.get(), &rd, &image, &f.stats);
    REQUIRE_MESSAGE(s == HSO_OK, hso_status_string(s));
    if (format == HSO_FORMAT_RGBA32F) std::memcpy(f.bytes.data(), aligned.data(), f.bytes.size());
    ++tally().renders;
    return f;
}

inline std::string channel_text(const Frame &f, size_t channel_index, hso_pixel_format format) {
    if (format == HSO_FORMAT_RGBA8) return std::to_string(int(f.bytes[channel_index]));
    float v;
    std::memcpy(&v, f.bytes.data() + channel_index * 4, 4);
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", double(v));
    return text;
}

inline bool shows_something(const Frame &f, hso_pixel_format format) {
    const size_t stride = pixel_bytes(format);
    for (size_t p = 0; p + stride <= f.bytes.size(); p += stride) {
        if (format == HSO_FORMAT_RGBA8) {
            if (f.bytes[p + 3] != 0) return true;
        } else {
            float alpha;
            std::memcpy(&alpha, f.bytes.data() + p + 12, 4);
            if (alpha > 0.0f) return true;
        }
    }
    return false;
}

// The candidate frame equals the reference frame byte for byte and counter for counter;
// otherwise one failure naming the first differing pixel, or the first differing counter
// with both sets of counters.
inline void require_same(const Frame &ref, const Frame &got, const std::string &label, uint32_t w,
                         hso_pixel_format format) {
    ++tally().comparisons;
    const size_t channel_bytes = format == HSO_FORMAT_RGBA32F ? 4 : 1;
    for (size_t b = 0; b < ref.bytes.size(); b += channel_bytes)
        if (std::memcmp(ref.bytes.data() + b, got.bytes.data() + b, channel_bytes) != 0) {
            const size_t channel = b / channel_bytes, px = channel / 4;
            FAIL_CHECK(label << ": first differing pixel (" << px % w << ", " << px / w << ") channel " << channel % 4
                             << " is " << channel_text(got, channel, format) << ", reference "
                             << channel_text(ref, channel, format));
            break;
        }
    std::string why;
    CHECK_MESSAGE(same_counters(got.stats, ref.stats, &why),
                  label << ": " << why << "\n  got:       " << counters_text(got.stats)
                        << "\n  reference: " << counters_text(ref.stats));
}

inline const char *format_name(hso_pixel_format format) { return format == HSO_FORMAT_RGBA32F ? "rgba32f" : "rgba8"; }

// Renders rd on the reference and every candidate and requires identical frames. Returns
// whether the reference image shows anything (some alpha > 0).
inline bool compare(const EngineSet &set, const std::string &label, const hso_render_desc &rd, uint32_t w, uint32_t h,
                    hso_pixel_format format) {
    const Frame ref = render_frame(*set.reference, rd, w, h, format);
    for (const Candidate &c : set.candidates)
        require_same(ref, render_frame(*c.engine, rd, w, h, format), label + " | " + format_name(format) + " | " + c.name +
                                                                         " vs " + set.reference_name,
                     w, format);
    const bool visible = shows_something(ref, format);
    if (visible) ++tally().visible;
    return visible;
}

}  // namespace hso_levels
