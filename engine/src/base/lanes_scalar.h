// One lane: the lane interface of kernel/lanes_avx2.h and lanes_avx512.h at W = 1, with real
// F / I / M types, so a lane body instantiated with scalar::Lanes *is* the scalar reference
// (issue 26 item 3): one body per function, one name per constant, bit identity by
// construction. Every operation is what the SIMD instruction does to one lane, edge cases
// included: min/max are MINPS/MAXPS (a < b ? a : b), truncate is CVTTPS2DQ (INT32_MIN when out
// of range or NaN), variable shifts of 32 or more give what VPSRLVD / VPSRAVD / VPSLLVD give,
// and integer arithmetic wraps. Plain baseline code: no intrinsics, nothing undefined.
#pragma once

#include <cstdint>
#include <cstring>

#include "base/compiler.h"

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace hso::scalar {

struct sf { float v; };
struct si { int32_t v; };
struct sm { bool m; };

struct DLanes;

struct Lanes {
    using DLanes = hso::scalar::DLanes;
    static constexpr int W = 1;
    using F = sf;
    using I = si;
    using M = sm;
    static HSO_INLINE sf set(float x) { return {x}; }
    static HSO_INLINE si seti(int32_t x) { return {x}; }
    static HSO_INLINE si iota() { return {0}; }
    static HSO_INLINE si loadi(const int32_t *p) { return {*p}; }
    static HSO_INLINE void store(float *p, sf a) { *p = a.v; }
    static HSO_INLINE void storei(int32_t *p, si a) { *p = a.v; }
    static HSO_INLINE sf load(const float *p) { return {*p}; }
    static HSO_INLINE sf loadu(const float *p) { return {*p}; }
    static HSO_INLINE sm lanes_below(int n) { return {0 < n}; }
    static HSO_INLINE sm mask_of(uint32_t b) { return {(b & 1u) != 0}; }
    // Lanes moved up by one, lane 0 taking prev's last: with one lane, prev's.
    static HSO_INLINE sf shift_in(sf prev, sf) { return prev; }
    // A 32-bit load at base + offset bytes.
    static HSO_INLINE si gather(const void *base, si offset) {
        int32_t x;
        std::memcpy(&x, static_cast<const char *>(base) + offset.v, sizeof x);
        return {x};
    }
    static HSO_INLINE si lookup16(const int32_t table[16], si index) { return {table[index.v & 15]}; }
    // The 8-float table row at rows + Stride * index[0]: out[c] = row[c].
    template <int Stride = 8>
    static HSO_INLINE void load_rows(const float *rows, const int32_t index[1], sf out[8]) {
        const float *row = rows + Stride * index[0];
        for (int c = 0; c < 8; ++c) out[c].v = row[c];
    }
};

HSO_INLINE sf operator+(sf a, sf b) { return {a.v + b.v}; }
HSO_INLINE sf operator-(sf a, sf b) { return {a.v - b.v}; }
HSO_INLINE sf operator*(sf a, sf b) { return {a.v * b.v}; }
HSO_INLINE sf operator/(sf a, sf b) { return {a.v / b.v}; }
HSO_INLINE sf sqrt(sf a) { return {__builtin_sqrtf(a.v)}; }
HSO_INLINE sf negate(sf a) { return {-a.v}; }
HSO_INLINE sf min(sf a, sf b) { return {a.v < b.v ? a.v : b.v}; }
HSO_INLINE sf max(sf a, sf b) { return {a.v > b.v ? a.v : b.v}; }
HSO_INLINE sf floor(sf a) { return {__builtin_floorf(a.v)}; }
HSO_INLINE sf ceil(sf a) { return {__builtin_ceilf(a.v)}; }
HSO_INLINE sm operator<(sf a, sf b) { return {a.v < b.v}; }
HSO_INLINE sm operator>(sf a, sf b) { return {a.v > b.v}; }
HSO_INLINE sm operator!=(sf a, sf b) { return {a.v != b.v}; }   // true when unordered, as NEQ_UQ
HSO_INLINE sm operator>=(sf a, sf b) { return {a.v >= b.v}; }
HSO_INLINE sm operator&(sm a, sm b) { return {a.m && b.m}; }
HSO_INLINE sm operator|(sm a, sm b) { return {a.m || b.m}; }
HSO_INLINE sm operator!(sm a) { return {!a.m}; }
HSO_INLINE sf select(sm m, sf a, sf b) { return m.m ? a : b; }
HSO_INLINE si select(sm m, si a, si b) { return m.m ? a : b; }
HSO_INLINE uint32_t bits(sm m) { return uint32_t(m.m); }
HSO_INLINE sf to_float(si a) { return {float(a.v)}; }
// CVTTPS2DQ: toward zero, INT32_MIN when the result does not fit (NaN included).
HSO_INLINE si truncate(sf a) {
    return {a.v >= -2147483648.0f && a.v < 2147483648.0f ? int32_t(a.v) : INT32_MIN};
}

HSO_INLINE int32_t wrap(uint32_t x) { return int32_t(x); }   // two's complement, as the lanes
HSO_INLINE si add_where(sm m, si a, si b) { return {m.m ? wrap(uint32_t(a.v) + uint32_t(b.v)) : a.v}; }
HSO_INLINE si increment_where(sm m, si a) { return {m.m ? wrap(uint32_t(a.v) + 1u) : a.v}; }
HSO_INLINE si decrement_where(sm m, si a) { return {m.m ? wrap(uint32_t(a.v) - 1u) : a.v}; }
HSO_INLINE si zero_outside(sm m, si a) { return {m.m ? a.v : 0}; }
HSO_INLINE int32_t reduce_min(si a) { return a.v; }
HSO_INLINE int32_t reduce_max(si a) { return a.v; }
HSO_INLINE si operator+(si a, si b) { return {wrap(uint32_t(a.v) + uint32_t(b.v))}; }
HSO_INLINE si operator-(si a, si b) { return {wrap(uint32_t(a.v) - uint32_t(b.v))}; }
HSO_INLINE si operator*(si a, si b) { return {wrap(uint32_t(a.v) * uint32_t(b.v))}; }
HSO_INLINE si operator&(si a, si b) { return {a.v & b.v}; }
HSO_INLINE si operator|(si a, si b) { return {a.v | b.v}; }
HSO_INLINE si min(si a, si b) { return {a.v < b.v ? a.v : b.v}; }
HSO_INLINE si max(si a, si b) { return {a.v > b.v ? a.v : b.v}; }
HSO_INLINE sm operator==(si a, si b) { return {a.v == b.v}; }
HSO_INLINE sm operator>(si a, si b) { return {a.v > b.v}; }
HSO_INLINE sm operator<(si a, si b) { return {a.v < b.v}; }
// The variable shifts take the count as unsigned: 32 or more shifts every bit out (the
// arithmetic one fills with the sign).
HSO_INLINE si shift_right_logical(si a, si n) { return {uint32_t(n.v) < 32 ? wrap(uint32_t(a.v) >> n.v) : 0}; }
HSO_INLINE si shift_right_arithmetic(si a, si n) { return {a.v >> (uint32_t(n.v) < 32 ? n.v : 31)}; }
HSO_INLINE si shift_left(si a, si n) { return {uint32_t(n.v) < 32 ? wrap(uint32_t(a.v) << n.v) : 0}; }
HSO_INLINE si shift_right_logical(si a, int n) { return {wrap(uint32_t(a.v) >> n)}; }
HSO_INLINE si shift_right_arithmetic(si a, int n) { return {a.v >> n}; }
HSO_INLINE si shift_left(si a, int n) { return {wrap(uint32_t(a.v) << n)}; }

// One double lane (ray set-up, ray_lanes.h).
struct sd { double v; };
struct smd { bool m; };

struct DLanes {
    static constexpr int W = 1;
    using D = sd;
    using M = smd;
    static HSO_INLINE sd set(double x) { return {x}; }
    static HSO_INLINE sd index(uint32_t first) { return {double(first)}; }
    static HSO_INLINE sd load(const double *p) { return {*p}; }
    static HSO_INLINE void store(double *p, sd a) { *p = a.v; }
};

HSO_INLINE sd operator+(sd a, sd b) { return {a.v + b.v}; }
HSO_INLINE sd operator-(sd a, sd b) { return {a.v - b.v}; }
HSO_INLINE sd operator*(sd a, sd b) { return {a.v * b.v}; }
HSO_INLINE sd operator/(sd a, sd b) { return {a.v / b.v}; }
HSO_INLINE sd sqrt(sd a) { return {__builtin_sqrt(a.v)}; }
HSO_INLINE sd abs(sd a) { return {__builtin_fabs(a.v)}; }
HSO_INLINE sd floor(sd a) { return {__builtin_floor(a.v)}; }
// The nearest float, as a double (what a Ray field stored from the lane holds). Through a
// volatile: GCC 12 at -O3 vectorised two of make_ray's three axes and dropped the conversions
// there, so the scalar level bounded a few rays from their unrounded doubles (on aneurism at
// 512x512 one ray made a node visit and a leap more than at the SIMD levels; ray_setup_test).
HSO_INLINE sd round_to_float(sd a) {
    volatile float f = float(a.v);
    return {double(f)};
}
HSO_INLINE sd min(sd a, sd b) { return {a.v < b.v ? a.v : b.v}; }
HSO_INLINE sd max(sd a, sd b) { return {a.v > b.v ? a.v : b.v}; }
HSO_INLINE smd operator<(sd a, sd b) { return {a.v < b.v}; }
HSO_INLINE smd operator>(sd a, sd b) { return {a.v > b.v}; }
HSO_INLINE smd operator<=(sd a, sd b) { return {a.v <= b.v}; }
HSO_INLINE smd operator==(sd a, sd b) { return {a.v == b.v}; }
HSO_INLINE smd operator!(smd a) { return {!a.m}; }
HSO_INLINE smd operator&(smd a, smd b) { return {a.m && b.m}; }
HSO_INLINE smd operator|(smd a, smd b) { return {a.m || b.m}; }
HSO_INLINE sd select(smd m, sd a, sd b) { return m.m ? a : b; }
HSO_INLINE uint32_t bits(smd m) { return uint32_t(m.m); }

// One 64-bit integer lane: the scalar traversal's lattice indices, which may pass 2^31 (a ray
// across 1000:1 voxels); the SIMD lanes take rays of at most kMaxLaneRay points. Only what
// leap_points (octree/leap.h) needs.
struct sl { int64_t v; };

HSO_INLINE sl operator+(sl a, sl b) { return {int64_t(uint64_t(a.v) + uint64_t(b.v))}; }
HSO_INLINE sl operator-(sl a, sl b) { return {int64_t(uint64_t(a.v) - uint64_t(b.v))}; }
HSO_INLINE sl select(sm m, sl a, sl b) { return m.m ? a : b; }
HSO_INLINE sf to_float(sl a) { return {float(a.v)}; }
// CVTTSS2SI to 64 bits: toward zero, INT64_MIN when the result does not fit (NaN included).
// On x86-64 the instruction itself (the range test would cost the scalar traversal's leaps).
HSO_INLINE sl truncate_wide(sf a) {
#if defined(__SSE2__) && defined(__x86_64__)
    return {_mm_cvttss_si64(_mm_set_ss(a.v))};
#else
    return {a.v >= -0x1p63f && a.v < 0x1p63f ? int64_t(a.v) : INT64_MIN};
#endif
}

}  // namespace hso::scalar
