// BENCHMARK-ONLY. The oracle: the floor no empty-space skipper can beat. It is not part of the
// public API (hso.h) nor of libhso.a: it is its own library (hso_oracle, engine/oracle/), built
// on the engine's internals, and only hso-bench and tests/engine/oracle_test.cpp link it.
//
// The oracle renders in three passes over the same render desc and image size:
//   1. oracle_count: a dense pass (every lattice point sampled, as HSO_ACCEL_NONE does) that
//      finds, per ray, the runs of consecutive lattice points whose sample contributes to the
//      pixel, and turns the per-ray run counts into offsets. The caller sizes its run buffer
//      from them (the engine allocates nothing).
//   2. oracle_record: the same dense pass again, writing the runs into the caller's buffer.
//   3. oracle_render: renders taking exactly the recorded samples and nothing else: no octree,
//      no distance map, no transparency test. Its time is the floor of sampling + compositing.
//
// "Contributes" means the sample changed the ray's accumulated colour. Every sample with zero
// opacity leaves it unchanged (integrate_sample's early-out), so the runs are the lattice points
// with non-zero opacity up to early ray termination; the only non-zero-opacity samples left out
// are ones whose weight (1 - A) * alpha rounds to zero, which change nothing either. The test is
// made on the result of the scalar reference integrate_sample itself, so it stays exact whatever
// the sampling code does inside. Replay hands the recorded runs to the engine's own kernel (the
// same make_ray and integrate_run as every traversal, at the engine's SIMD level), so the oracle
// image equals the HSO_ACCEL_NONE image bit for bit (hso-bench checks it on every scene;
// tests/engine/oracle_test.cpp pins it).
//
// The three calls must get the same engine state (transfer function), render desc and image
// size; oracle_record refuses run counts that disagree with the buffer, and replay never reads
// outside a ray's runs. All three run on the engine's workers in 16x16 tiles and must not
// overlap another call on the engine (they get HSO_ERROR_BUSY).
//
// TRAVERSAL ALONE. The same library measures what an accelerator's traversal costs by itself,
// without sampling, so a render's time can be split into ray set-up, traversal and sampling:
//   1. traversal_stops: a real render (HSO_ACCEL_NONE through the engine's integrator, at the
//      engine's SIMD level) that records, per ray, the lattice index at which early ray
//      termination stopped it, or -1 if the ray ran to its end (or missed the volume).
//   2. traversal_render(SetUp): the rays of every pixel as the engine's kernel makes them (a
//      row of a tile at a time; several at once at the SIMD levels) and nothing else.
//   3. traversal_render(Traverse): the rays, then the traversal hso_render would use for the
//      desc's accelerator, leap and resume: the kernel's traversal across rays where the
//      engine's level has one (octree and half-skewed at the SIMD levels), else the scalar
//      source of runs (NoneRuns, OctreeRuns or DistanceMapRuns) driven exactly as trace_ray
//      drives it. In place of the integrator a stand-in that only asks whether the run holds
//      the recorded point (pre-integrated, it may be the point just before the run, the front
//      of the segment reaching into it), and if so ends the ray there; it also gives the ray an
//      opacity above 0 from the run holding the recorded first one on. Nothing is sampled;
//      the traversal across rays stores its (unsampled) pixels into the image, the scalar path
//      writes none.
// Why the traversal pass does the real render's work and no other: a traversal never looks at a
// sample (it reads only the octrees or the map and the ray's geometry), and the only things the
// integrator tells it are where the ray terminated and whether its opacity is still 0, which
// step 1 recorded from a real render.
// Every accelerator terminates a ray at the same lattice point as HSO_ACCEL_NONE (they skip only
// points of zero opacity, which leave the accumulator unchanged), so one recording serves all
// of them. The stand-in counts samples as integrate_run does (a run's points up to and including
// the terminating one), so the pass's counters equal the real render's, every field but the
// clock: hso-bench checks that on every scene it measures, which shows the pass stopped every
// ray where the render did. Its time minus the set-up pass's is the traversal's cost: its cost in
// isolation, since in a render the sampler's loads compete with it for caches and branch
// predictors, so the traversal's share of a render can be somewhat larger than this suggests.
#pragma once

#include <cstdint>

#include "base/run.h"
#include "hso/hso.h"

namespace hso {

// Lattice points [begin, end) of one ray, all contributing.
using OracleRun = Run;

// The caller's recording. Ray r (pixel x, y is r = y * width + x) owns
// runs[ray_start[r] .. ray_start[r + 1]).
struct OracleRecording {
    uint64_t *ray_start;   // width * height + 1 entries
    OracleRun *runs;       // ray_start[width * height] entries
};

// Pass 1. Fills ray_start (width * height + 1 entries, caller's memory) with the offsets of each
// ray's runs; ray_start[width * height] is the number of runs to allocate. Writes nothing to
// the image. Returns what hso_render would for a bad engine, desc or image.
hso_status oracle_count(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                        uint64_t *ray_start);

// Pass 2. Writes every ray's runs into recording.runs. HSO_ERROR_INVALID_ARGUMENT if a ray's
// run count differs from what ray_start says (the desc, image or transfer function changed
// since oracle_count); runs are then incomplete, and no write ever goes past a ray's slots.
hso_status oracle_record(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                         const OracleRecording &recording);

// Pass 3. Renders the image from the recording alone. stats (may be NULL) counts like
// hso_render: samples, lattice points and terminations as HSO_ACCEL_NONE would; node visits,
// leaps and level shifts are zero; skipped = lattice points not sampled; nanoseconds = wall time.
hso_status oracle_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                         const OracleRecording &recording, hso_render_stats *stats);

// What the integrator tells a traversal about one ray: where it terminated, and where its
// opacity first rose above 0 (the length of its runs after the first follows that, run.h).
struct RayStop {
    int64_t stop;            // the lattice index the ray terminated at, or -1
    int64_t first_opacity;   // the first lattice index whose sample left the ray's opacity above 0, or -1
};

// Traversal alone, step 1. Writes stops[y * width + x] (width * height entries, caller's memory)
// for the ray of pixel (x, y) in an HSO_ACCEL_NONE render with this desc (its accelerator is
// ignored). Writes nothing to the image.
hso_status traversal_stops(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                           RayStop *stops);

enum class TraversalPass {
    SetUp,     // make_ray for every pixel, bounded by the ray bounds as hso_render bounds it
    Traverse   // the same rays, then the desc's accelerator's runs up to the recorded stops
};

// Traversal alone, steps 2 and 3, for the desc's accelerator, leap and resume. Traverse needs
// the stops traversal_stops wrote for the same engine state (transfer function), camera, step,
// jitter and image size; SetUp ignores them (NULL is fine). stats (may be NULL): Traverse counts
// exactly what hso_render with that accelerator counts; SetUp counts rays_hit and the hit rays'
// lattice points; nanoseconds = wall time of the whole call, its set-up (prepare_render)
// included as in hso_render. Writes nothing to the image.
hso_status traversal_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                            const RayStop *stops, TraversalPass pass, hso_render_stats *stats);

}  // namespace hso
