// 16 float / int32 lanes on AVX-512 (F, BW, VL, DQ). Included only by kernel_avx512.cpp, which
// is compiled for that instruction set. Every operation is the IEEE operation the scalar
// reference performs, in the same order (no fused multiply-add: -ffp-contract=off, and no
// approximate reciprocal or square root), so each lane computes the scalar bits.
#pragma once

// GCC 12's AVX-512 headers build some values from _mm512_undefined_*(), which its
// -Wmaybe-uninitialized (and, inlined into a function taking lanes by value, -Wuninitialized)
// reports as uninitialised (GCC bug 105593); silenced for them alone (clang has no such warning).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <cstdint>

#include "base/compiler.h"

namespace hso::avx512 {

struct vf { __m512 v; };
struct vi { __m512i v; };
struct vm { __mmask16 m; };

struct DLanes;

struct Lanes {
    using DLanes = hso::avx512::DLanes;
    static constexpr int W = 16;
    using F = vf;
    using I = vi;
    using M = vm;
    static HSO_INLINE vf set(float x) { return {_mm512_set1_ps(x)}; }
    static HSO_INLINE vi seti(int32_t x) { return {_mm512_set1_epi32(x)}; }
    static HSO_INLINE vi iota() { return {_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)}; }
    static HSO_INLINE vi loadi(const int32_t *p) { return {_mm512_load_si512(p)}; }
    static HSO_INLINE void store(float *p, vf a) { _mm512_store_ps(p, a.v); }
    static HSO_INLINE void storei(int32_t *p, vi a) { _mm512_store_si512(p, a.v); }
    static HSO_INLINE vf load(const float *p) { return {_mm512_load_ps(p)}; }
    static HSO_INLINE vf loadu(const float *p) { return {_mm512_loadu_ps(p)}; }
    static HSO_INLINE vm lanes_below(int n) { return {__mmask16((uint32_t(1) << n) - 1)}; }
    static HSO_INLINE vm mask_of(uint32_t b) { return {__mmask16(b)}; }   // lane j set where bit j of b is
    // Lanes moved up by one, lane 0 taking prev's last: prev[15], a[0], ..., a[14].
    static HSO_INLINE vf shift_in(vf prev, vf a) {
        return {_mm512_castsi512_ps(_mm512_alignr_epi32(_mm512_castps_si512(a.v), _mm512_castps_si512(prev.v), 15))};
    }
    // 32-bit loads at base + offset[j] bytes (every offset must be valid, in every lane).
    static HSO_INLINE vi gather(const void *base, vi offset) { return {_mm512_i32gather_epi32(offset.v, base, 1)}; }
    // table[index[j]] for a table of 16 int32 (index 0..15).
    static HSO_INLINE vi lookup16(const int32_t table[16], vi index) {
        return {_mm512_permutexvar_epi32(index.v, _mm512_loadu_si512(table))};
    }

    // The 8-float table rows of 16 lanes (row j at rows + Stride * index[j], 32-byte aligned
    // when Stride is 8), transposed: out[c][j] = row_j[c].
    template <int Stride = 8>
    static HSO_INLINE void load_rows(const float *rows, const int32_t index[16], vf out[8]) {
        __m256 r[16];
        for (int j = 0; j < 16; ++j)
            r[j] = Stride % 8 == 0 ? _mm256_load_ps(rows + Stride * index[j]) : _mm256_loadu_ps(rows + Stride * index[j]);
        // z holds two rows, one per 256-bit half, in the order that makes the last shuffle
        // produce the lanes in order: z0..3 = rows (0|4)..(3|7), z4..7 = rows (8|12)..(11|15).
        __m512 z[8];
        for (int i = 0; i < 4; ++i) {
            z[i] = _mm512_insertf32x8(_mm512_castps256_ps512(r[i]), r[i + 4], 1);
            z[i + 4] = _mm512_insertf32x8(_mm512_castps256_ps512(r[i + 8]), r[i + 12], 1);
        }
        // The classic 8x8 transpose inside each 128-bit lane...
        __m512 t[8], u[8];
        for (int i = 0; i < 8; i += 4) {
            t[i + 0] = _mm512_unpacklo_ps(z[i + 0], z[i + 1]);
            t[i + 1] = _mm512_unpackhi_ps(z[i + 0], z[i + 1]);
            t[i + 2] = _mm512_unpacklo_ps(z[i + 2], z[i + 3]);
            t[i + 3] = _mm512_unpackhi_ps(z[i + 2], z[i + 3]);
            u[i + 0] = _mm512_shuffle_ps(t[i + 0], t[i + 2], 0x44);
            u[i + 1] = _mm512_shuffle_ps(t[i + 0], t[i + 2], 0xEE);
            u[i + 2] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0x44);
            u[i + 3] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0xEE);
        }
        // ...then 128-bit blocks gathered across the two halves.
        for (int c = 0; c < 4; ++c) {
            out[c].v = _mm512_shuffle_f32x4(u[c], u[c + 4], 0x88);
            out[c + 4].v = _mm512_shuffle_f32x4(u[c], u[c + 4], 0xDD);
        }
    }
};

HSO_INLINE vf operator+(vf a, vf b) { return {_mm512_add_ps(a.v, b.v)}; }
HSO_INLINE vf operator-(vf a, vf b) { return {_mm512_sub_ps(a.v, b.v)}; }
HSO_INLINE vf operator*(vf a, vf b) { return {_mm512_mul_ps(a.v, b.v)}; }
HSO_INLINE vf operator/(vf a, vf b) { return {_mm512_div_ps(a.v, b.v)}; }
HSO_INLINE vf sqrt(vf a) { return {_mm512_sqrt_ps(a.v)}; }
HSO_INLINE vf negate(vf a) { return {_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(int32_t(0x80000000u))))}; }
// min: a < b ? a : b; max: a > b ? a : b (what MINPS and MAXPS compute, NaN and zeros included).
HSO_INLINE vf min(vf a, vf b) { return {_mm512_min_ps(a.v, b.v)}; }
HSO_INLINE vf max(vf a, vf b) { return {_mm512_max_ps(a.v, b.v)}; }
HSO_INLINE vf floor(vf a) { return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vf ceil(vf a) { return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vm operator<(vf a, vf b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
HSO_INLINE vm operator>(vf a, vf b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
HSO_INLINE vm operator!=(vf a, vf b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
HSO_INLINE vm operator>=(vf a, vf b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
HSO_INLINE vm operator!(vm a) { return {_knot_mask16(a.m)}; }
HSO_INLINE vm operator&(vm a, vm b) { return {_kand_mask16(a.m, b.m)}; }
HSO_INLINE vm operator|(vm a, vm b) { return {_kor_mask16(a.m, b.m)}; }
HSO_INLINE vf select(vm m, vf a, vf b) { return {_mm512_mask_blend_ps(m.m, b.v, a.v)}; }
HSO_INLINE vi select(vm m, vi a, vi b) { return {_mm512_mask_blend_epi32(m.m, b.v, a.v)}; }
HSO_INLINE uint32_t bits(vm m) { return uint32_t(m.m); }
HSO_INLINE vf to_float(vi a) { return {_mm512_cvtepi32_ps(a.v)}; }
HSO_INLINE vi truncate(vf a) { return {_mm512_cvttps_epi32(a.v)}; }

// a + b where m is set, a elsewhere; a + 1 where m is set.
HSO_INLINE vi add_where(vm m, vi a, vi b) { return {_mm512_mask_add_epi32(a.v, m.m, a.v, b.v)}; }
HSO_INLINE vi increment_where(vm m, vi a) { return add_where(m, a, vi{_mm512_set1_epi32(1)}); }
HSO_INLINE vi decrement_where(vm m, vi a) { return {_mm512_mask_sub_epi32(a.v, m.m, a.v, _mm512_set1_epi32(1))}; }
HSO_INLINE vi zero_outside(vm m, vi a) { return {_mm512_maskz_mov_epi32(m.m, a.v)}; }   // m ? a : 0
HSO_INLINE int32_t reduce_min(vi a) { return _mm512_reduce_min_epi32(a.v); }
HSO_INLINE int32_t reduce_max(vi a) { return _mm512_reduce_max_epi32(a.v); }
HSO_INLINE vi operator+(vi a, vi b) { return {_mm512_add_epi32(a.v, b.v)}; }
HSO_INLINE vi operator-(vi a, vi b) { return {_mm512_sub_epi32(a.v, b.v)}; }
HSO_INLINE vi operator*(vi a, vi b) { return {_mm512_mullo_epi32(a.v, b.v)}; }
HSO_INLINE vi operator&(vi a, vi b) { return {_mm512_and_si512(a.v, b.v)}; }
HSO_INLINE vi min(vi a, vi b) { return {_mm512_min_epi32(a.v, b.v)}; }
HSO_INLINE vi max(vi a, vi b) { return {_mm512_max_epi32(a.v, b.v)}; }
HSO_INLINE vi operator|(vi a, vi b) { return {_mm512_or_si512(a.v, b.v)}; }
HSO_INLINE vm operator==(vi a, vi b) { return {_mm512_cmpeq_epi32_mask(a.v, b.v)}; }
HSO_INLINE vm operator>(vi a, vi b) { return {_mm512_cmpgt_epi32_mask(a.v, b.v)}; }
HSO_INLINE vm operator<(vi a, vi b) { return {_mm512_cmplt_epi32_mask(a.v, b.v)}; }
HSO_INLINE vi shift_right_logical(vi a, vi n) { return {_mm512_srlv_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_right_arithmetic(vi a, vi n) { return {_mm512_srav_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_left(vi a, vi n) { return {_mm512_sllv_epi32(a.v, n.v)}; }
HSO_INLINE vi shift_right_logical(vi a, int n) { return {_mm512_srli_epi32(a.v, n)}; }
HSO_INLINE vi shift_right_arithmetic(vi a, int n) { return {_mm512_srai_epi32(a.v, n)}; }
HSO_INLINE vi shift_left(vi a, int n) { return {_mm512_slli_epi32(a.v, n)}; }

// 8 double lanes (ray set-up, ray_lanes.h).
struct vd { __m512d v; };
struct vmd { __mmask8 m; };

struct DLanes {
    static constexpr int W = 8;
    using D = vd;
    using M = vmd;
    static HSO_INLINE vd set(double x) { return {_mm512_set1_pd(x)}; }
    static HSO_INLINE vd index(uint32_t first) {  // first, first + 1, ..., exactly
        return {_mm512_add_pd(_mm512_set1_pd(double(first)), _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7))};
    }
    static HSO_INLINE vd load(const double *p) { return {_mm512_load_pd(p)}; }
    static HSO_INLINE void store(double *p, vd a) { _mm512_store_pd(p, a.v); }
};

HSO_INLINE vd operator+(vd a, vd b) { return {_mm512_add_pd(a.v, b.v)}; }
HSO_INLINE vd operator-(vd a, vd b) { return {_mm512_sub_pd(a.v, b.v)}; }
HSO_INLINE vd operator*(vd a, vd b) { return {_mm512_mul_pd(a.v, b.v)}; }
HSO_INLINE vd operator/(vd a, vd b) { return {_mm512_div_pd(a.v, b.v)}; }
HSO_INLINE vd sqrt(vd a) { return {_mm512_sqrt_pd(a.v)}; }
HSO_INLINE vd abs(vd a) { return {_mm512_abs_pd(a.v)}; }
HSO_INLINE vd floor(vd a) { return {_mm512_roundscale_pd(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
HSO_INLINE vd round_to_float(vd a) { return {_mm512_cvtps_pd(_mm512_cvtpd_ps(a.v))}; }
HSO_INLINE vd min(vd a, vd b) { return {_mm512_min_pd(a.v, b.v)}; }   // a < b ? a : b
HSO_INLINE vd max(vd a, vd b) { return {_mm512_max_pd(a.v, b.v)}; }   // a > b ? a : b
HSO_INLINE vmd operator<(vd a, vd b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
HSO_INLINE vmd operator>(vd a, vd b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
HSO_INLINE vmd operator<=(vd a, vd b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
HSO_INLINE vmd operator==(vd a, vd b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }
HSO_INLINE vmd operator!(vmd a) { return {_knot_mask8(a.m)}; }
HSO_INLINE vmd operator&(vmd a, vmd b) { return {_kand_mask8(a.m, b.m)}; }
HSO_INLINE vmd operator|(vmd a, vmd b) { return {_kor_mask8(a.m, b.m)}; }
HSO_INLINE vd select(vmd m, vd a, vd b) { return {_mm512_mask_blend_pd(m.m, b.v, a.v)}; }
HSO_INLINE uint32_t bits(vmd m) { return uint32_t(m.m); }

}  // namespace hso::avx512
