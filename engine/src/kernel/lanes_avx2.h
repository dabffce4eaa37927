// 8 float / int32 lanes on AVX2. Included only by kernel_avx2.cpp, which is compiled for that
// instruction set. Every operation is the IEEE operation the scalar reference performs, in the
// same order (no fused multiply-add: -ffp-contract=off, and no approximate reciprocal or square
// root), so each lane computes the scalar bits.
#pragma once

#include <immintrin.h>

#include <cstdint>

#include "base/compiler.h"

namespace hso::avx2 {

struct vf { __m256 v; };
struct vi { __m256i v; };
struct vm { __m256 m; };   // all-ones lanes where true (compare results)

struct DLanes;

struct Lanes {
    using DLanes = hso::avx2::DLanes;
    static constexpr int W = 8;
    using F = vf;
    using I = vi;
    using M = vm;
    static HSO_INLINE vf set(float x) { return {_mm256_set1_ps(x)}; }
    static HSO_INLINE vi seti(int32_t x) { return {_mm256_set1_epi32(x)}; }
    static HSO_INLINE vi iota() { return {_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)}; }
    static HSO_INLINE vi loadi(const int32_t *p) { return {_mm256_load_si256(reinterpret_cast<const __m256i *>(p))}; }
    static HSO_INLINE void store(float *p, vf a) { _mm256_store_ps(p, a.v); }
    static HSO_INLINE void storei(int32_t *p, vi a) { _mm256_store_si256(reinterpret_cast<__m256i *>(p), a.v); }
    static HSO_INLINE vf load(const float *p) { return {_mm256_load_ps(p)}; }
    static HSO_INLINE vf loadu(const float *p) { return {_mm256_loadu_ps(p)}; }
    static HSO_INLINE vm lanes_below(int n) {
        return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)))};
    }
    // The mask whose lane j is set where bit j of b is.
    static HSO_INLINE vm mask_of(uint32_t b) {
        const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256i set = _mm256_and_si256(_mm256_set1_epi32(int32_t(b)), bit);
        return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(set, bit))};
    }
    // Lanes moved up by one, lane 0 taking prev's last: prev[7], a[0], ..., a[6].
    static HSO_INLINE vf shift_in(vf prev, vf a) {
        const __m256i up = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
        return {_mm256_blend_ps(_mm256_permutevar8x32_ps(a.v, up), _mm256_permutevar8x32_ps(prev.v, up), 1)};
    }
    // 32-bit loads at base + offset[j] bytes (every offset must be valid, in every lane).
    static HSO_INLINE vi gather(const void *base, vi offset) {
        return {_mm256_i32gather_epi32(static_cast<const int *>(base), offset.v, 1)};
    }
    // table[index[j]] for a table of 16 int32 (index 0..15): two 8-entry permutes.
    static HSO_INLINE vi lookup16(const int32_t table[16], vi index) {
        const __m256i lo = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i *>(table)), index.v);
        const __m256i hi = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i *>(table + 8)), index.v);
        return {_mm256_blendv_epi8(lo, hi, _mm256_cmpgt_epi32(index.v, _mm256_set1_epi32(7)))};
    }

    // The 8-float table rows of 8 lanes (row j at rows + Stride * index[j], 32-byte aligned
    // when Stride is 8), transposed: out[c][j] = row_j[c]. The classic 8x8 transpose.
    template <int Stride = 8>
    static HSO_INLINE void load_rows(const float *rows, const int32_t index[8], vf out[8]) {
        __m256 r[8], t[8], u[8];
        for (int j = 0; j < 8; ++j)
            r[j] = Stride % 8 == 0 ? _mm256_load_ps(rows + Stride * index[j]) : _mm256_loadu_ps(rows + Stride * index[j]);
        for (int i = 0; i < 8; i += 4) {
            t[i + 0] = _mm256_unpacklo_ps(r[i + 0], r[i + 1]);
            t[i + 1] = _mm256_unpackhi_ps(r[i + 0], r[i + 1]);
            t[i + 2] = _mm256_unpacklo_ps(r[i + 2], r[i + 3]);
            t[i + 3] = _mm256_unpackhi_ps(r[i + 2], r[i + 3]);
            u[i + 0] = _mm256_shuffle_ps(t[i + 0], t[i + 2], 0x44);
            u[i + 1] = _mm256_shuffle_ps(t[i + 0], t[i + 2], 0xEE);
            u[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0x44);
            u[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0xEE);
        }
        for (int c = 0; c < 4; ++c) {
            out[c].v = _mm256_permute2f128_ps(u[c], u[c + 4], 0x20);
            out[c + 4].v = _mm256_permute2f128_ps(u[c], u[c + 4], 0x31);
        }
    }
};

HSO_INLINE vf operator+(vf a, vf b) { return {_mm256_add_ps(a.v, b.v)}; }
HSO_INLINE vf operator-(vf a, vf b) { return {_mm256_sub_ps(a.v, b.v)}; }
HSO_INLINE vf operator*(vf a, vf b) { return {_mm256_mul_ps(a.v, b.v)}; }
HSO_INLINE vf operator/(vf a, vf b) { return {_mm256_div_ps(a.v, b.v)}; }
HSO_INLINE vf sqrt(vf a) { return {_mm256_sqrt_ps(a.v)}; }
HSO_INLINE vf negate(vf a) { return {_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))}; }
// min: a < b ? a : b; max: a > b ? a : b (what MINPS and MAXPS compute, NaN and zeros included).
HSO_INLINE vf min(vf a, vf b) { return {_mm256_min_ps(a.v, b.v)}; }
HSO_INLINE vf max(vf a, vf b) { return {_mm256_max_ps(a.v, b.v)}; }
HSO_INLINE vf floor(vf a) { return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vf ceil(vf a) { return {_mm256_round_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vm operator<(vf a, vf b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
HSO_INLINE vm operator>(vf a, vf b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
HSO_INLINE vm operator!=(vf a, vf b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_NEQ_UQ)}; }
HSO_INLINE vm operator>=(vf a, vf b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
HSO_INLINE vm operator&(vm a, vm b) { return {_mm256_and_ps(a.m, b.m)}; }
HSO_INLINE vm operator|(vm a, vm b) { return {_mm256_or_ps(a.m, b.m)}; }
HSO_INLINE vm operator!(vm a) { return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))}; }
HSO_INLINE vf select(vm m, vf a, vf b) { return {_mm256_blendv_ps(b.v, a.v, m.m)}; }
HSO_INLINE vi select(vm m, vi a, vi b) {
    return {_mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.m))};
}
HSO_INLINE uint32_t bits(vm m) { return uint32_t(_mm256_movemask_ps(m.m)); }
HSO_INLINE vf to_float(vi a) { return {_mm256_cvtepi32_ps(a.v)}; }
HSO_INLINE vi truncate(vf a) { return {_mm256_cvttps_epi32(a.v)}; }

// a + b where m is set, a elsewhere; a + 1 where m is set (a mask lane is -1 or 0).
HSO_INLINE vi add_where(vm m, vi a, vi b) { return {_mm256_add_epi32(a.v, _mm256_and_si256(_mm256_castps_si256(m.m), b.v))}; }
HSO_INLINE vi increment_where(vm m, vi a) { return {_mm256_sub_epi32(a.v, _mm256_castps_si256(m.m))}; }
HSO_INLINE vi decrement_where(vm m, vi a) { return {_mm256_add_epi32(a.v, _mm256_castps_si256(m.m))}; }
HSO_INLINE vi zero_outside(vm m, vi a) { return {_mm256_and_si256(_mm256_castps_si256(m.m), a.v)}; }  // m ? a : 0
HSO_INLINE int32_t reduce_min(vi a) {
    __m128i m = _mm_min_epi32(_mm256_castsi256_si128(a.v), _mm256_extracti128_si256(a.v, 1));
    m = _mm_min_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm_cvtsi128_si32(_mm_min_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(2, 3, 0, 1))));
}
HSO_INLINE int32_t reduce_max(vi a) {
    __m128i m = _mm_max_epi32(_mm256_castsi256_si128(a.v), _mm256_extracti128_si256(a.v, 1));
    m = _mm_max_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm_cvtsi128_si32(_mm_max_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(2, 3, 0, 1))));
}
HSO_INLINE vi operator+(vi a, vi b) { return {_mm256_add_epi32(a.v, b.v)}; }
HSO_INLINE vi operator-(vi a, vi b) { return {_mm256_sub_epi32(a.v, b.v)}; }
HSO_INLINE vi operator*(vi a, vi b) { return {_mm256_mullo_epi32(a.v, b.v)}; }
HSO_INLINE vi operator&(vi a, vi b) { return {_mm256_and_si256(a.v, b.v)}; }
HSO_INLINE vi min(vi a, vi b) { return {_mm256_min_epi32(a.v, b.v)}; }
HSO_INLINE vi max(vi a, vi b) { return {_mm256_max_epi32(a.v, b.v)}; }
HSO_INLINE vi operator|(vi a, vi b) { return {_mm256_or_si256(a.v, b.v)}; }
HSO_INLINE vm operator==(vi a, vi b) { return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(a.v, b.v))}; }
HSO_INLINE vm operator>(vi a, vi b) { return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, b.v))}; }
HSO_INLINE vm operator<(vi a, vi b) { return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v))}; }
HSO_INLINE vi shift_right_logical(vi a, vi n) { return {_mm256_srlv_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_right_arithmetic(vi a, vi n) { return {_mm256_srav_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_left(vi a, vi n) { return {_mm256_sllv_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_right_logical(vi a, int n) { return {_mm256_srli_epi32(a.v, n)}; }
HSO_INLINE vi shift_right_arithmetic(vi a, int n) { return {_mm256_srai_epi32(a.v, n)}; }
HSO_INLINE vi shift_left(vi a, int n) { return {_mm256_slli_epi32(a.v, n)}; }

// 4 double lanes (ray set-up, ray_lanes.h).
struct vd { __m256d v; };
struct vmd { __m256d m; };

struct DLanes {
    static constexpr int W = 4;
    using D = vd;
    using M = vmd;
    static HSO_INLINE vd set(double x) { return {_mm256_set1_pd(x)}; }
    static HSO_INLINE vd index(uint32_t first) {  // first, first + 1, ..., exactly
        return {_mm256_add_pd(_mm256_set1_pd(double(first)), _mm256_setr_pd(0, 1, 2, 3))};
    }
    static HSO_INLINE vd load(const double *p) { return {_mm256_load_pd(p)}; }
    static HSO_INLINE void store(double *p, vd a) { _mm256_store_pd(p, a.v); }
};

HSO_INLINE vd operator+(vd a, vd b) { return {_mm256_add_pd(a.v, b.v)}; }
HSO_INLINE vd operator-(vd a, vd b) { return {_mm256_sub_pd(a.v, b.v)}; }
HSO_INLINE vd operator*(vd a, vd b) { return {_mm256_mul_pd(a.v, b.v)}; }
HSO_INLINE vd operator/(vd a, vd b) { return {_mm256_div_pd(a.v, b.v)}; }
HSO_INLINE vd sqrt(vd a) { return {_mm256_sqrt_pd(a.v)}; }
HSO_INLINE vd abs(vd a) { return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)}; }
HSO_INLINE vd floor(vd a) { return {_mm256_round_pd(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vd round_to_float(vd a) { return {_mm256_cvtps_pd(_mm256_cvtpd_ps(a.v))}; }
HSO_INLINE vd min(vd a, vd b) { return {_mm256_min_pd(a.v, b.v)}; }   // a < b ? a : b
HSO_INLINE vd max(vd a, vd b) { return {_mm256_max_pd(a.v, b.v)}; }   // a > b ? a : b
HSO_INLINE vmd operator<(vd a, vd b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
HSO_INLINE vmd operator>(vd a, vd b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
HSO_INLINE vmd operator<=(vd a, vd b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
HSO_INLINE vmd operator==(vd a, vd b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_EQ_OQ)}; }
HSO_INLINE vmd operator!(vmd a) { return {_mm256_xor_pd(a.m, _mm256_castsi256_pd(_mm256_set1_epi32(-1)))}; }
HSO_INLINE vmd operator&(vmd a, vmd b) { return {_mm256_and_pd(a.m, b.m)}; }
HSO_INLINE vmd operator|(vmd a, vmd b) { return {_mm256_or_pd(a.m, b.m)}; }
HSO_INLINE vd select(vmd m, vd a, vd b) { return {_mm256_blendv_pd(b.v, a.v, m.m)}; }
HSO_INLINE uint32_t bits(vmd m) { return uint32_t(_mm256_movemask_pd(m.m)); }

}  // namespace hso::avx2
