// BENCHMARK-ONLY. The oracle: the floor no empty-space skipper can beat. It is not part of the
// public API (hso.h) nor of libhso.a: it is its own library (hso_oracle, engine/oracle/), built
// on the engine's internals, and only hso-bench and tests/oracle_test.cpp link it.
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
// tests/oracle_test.cpp pins it).
//
// The three calls must get the same engine state (transfer function), render desc and image
// size; oracle_record refuses run counts that disagree with the buffer, and replay never reads
// outside a ray's runs. All three run on the engine's workers in 16x16 tiles and must not
// overlap another call on the engine (they get HSO_ERROR_BUSY).
#pragma once

#include <cstdint>

#include "hso/hso.h"
#include "run.h"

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

}  // namespace hso
