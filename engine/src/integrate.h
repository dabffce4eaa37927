// What happens at a lattice point that is sampled: trilinear interpolation, post-interpolative
// classification, optional Blinn-Phong headlight shading, front-to-back compositing and early
// ray termination. Every traversal calls this one function, so they composite identically.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine.h"
#include "ray.h"
#include "render_setup.h"

namespace hso {

struct RayAccum {
    float rgba[4];   // premultiplied
};

// Headlight Blinn-Phong: the light sits at the eye, so the half vector is the view vector.
constexpr float kAmbient = 0.25f, kDiffuse = 0.75f, kSpecular = 0.3f;  // shininess 32

template <class T>
HSO_INLINE float shade_factor_and_specular(const RenderSetup &rs, const Ray &ray, const float p[3],
                                       float *specular) {
    float g[3];
    for (int a = 0; a < 3; ++a) {
        float q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
        q0[a] -= 1.0f;
        q1[a] += 1.0f;
        g[a] = (sample_trilinear<T>(rs.volume, q1) - sample_trilinear<T>(rs.volume, q0)) *
               rs.gradient_scale[a];
    }
    const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (!(len2 > 1e-12f)) {  // flat field: no normal, light it as if it faced the eye
        *specular = 0.0f;
        return kAmbient + kDiffuse;
    }
    float ndotv = (g[0] * ray.view[0] + g[1] * ray.view[1] + g[2] * ray.view[2]) / std::sqrt(len2);
    ndotv = ndotv < 0.0f ? -ndotv : ndotv;  // two-sided
    ndotv = ndotv > 1.0f ? 1.0f : ndotv;
    float s = ndotv * ndotv;                // ^2
    s *= s;                                 // ^4
    s *= s;                                 // ^8
    s *= s;                                 // ^16
    s *= s;                                 // ^32
    *specular = kSpecular * s;
    return kAmbient + kDiffuse * ndotv;
}

// Samples lattice point k at position p and composites it. Returns true when the ray is
// terminated (its opacity reached rs.termination).
template <class T, bool Shade>
HSO_INLINE bool integrate_sample(const RenderSetup &rs, const Ray &ray, const float p[3],
                             RayAccum &acc, WorkerCounters &counters) {
    ++counters.samples;
    float c[4];
    rs.classifier.classify(sample_trilinear<T>(rs.volume, p), c);
    const float alpha = c[3];
    if (alpha == 0.0f) return false;  // contributes exactly nothing; skipped space is all this
    if (Shade) {
        float specular;
        const float k = shade_factor_and_specular<T>(rs, ray, p, &specular);
        for (int i = 0; i < 3; ++i) {
            const float v = c[i] * k + specular;
            c[i] = v < 1.0f ? v : 1.0f;
        }
    }
    // Front to back: colour += w * c, opacity += w (as w * 1, the same bits).
    const float w = (1.0f - acc.rgba[3]) * alpha;
    c[3] = 1.0f;
    for (int i = 0; i < 4; ++i) acc.rgba[i] += w * c[i];
    return acc.rgba[3] >= rs.termination;
}

}  // namespace hso
