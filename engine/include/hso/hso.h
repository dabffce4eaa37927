/*
 * hso.h — the whole public API of hso, a CPU volume ray caster built on the half-skewed octree
 * of Lim & Shin (2007). C99; link libhso.a (and -lpthread).
 *
 * ============================================================================================
 * QUICK START
 * ============================================================================================
 *
 *     hso_engine_desc desc = {0};
 *     desc.volume.voxels = voxels;              // caller's array, x fastest; must outlive the engine
 *     desc.volume.type = HSO_VOXEL_UINT8;
 *     desc.volume.dims[0] = 256; desc.volume.dims[1] = 256; desc.volume.dims[2] = 128;
 *
 *     hso_memory_requirements req;
 *     hso_engine_memory_requirements(&desc, &req);
 *     void *block = aligned_alloc(req.alignment, req.size);   // any memory the caller owns
 *     hso_engine *engine;
 *     if (hso_engine_create(&desc, block, req.size, &engine) != HSO_OK) ...
 *
 *     float rgba[2 * 4] = {0, 0, 0, 0,   1, 1, 1, 0.05f};  // two entries: a linear ramp
 *     hso_transfer_function_desc tf = {0};
 *     tf.rgba = rgba; tf.entry_count = 2; tf.window_lo = 20; tf.window_hi = 255;
 *     hso_engine_set_transfer_function(engine, &tf);
 *
 *     hso_render_desc rd = {0};                 // zero = defaults; the camera frames the volume
 *     hso_image image = {0};
 *     image.pixels = pixels; image.width = 512; image.height = 512; image.format = HSO_FORMAT_RGBA8;
 *     hso_render(engine, &rd, &image, NULL);
 *
 *     hso_engine_destroy(engine);               // joins the worker thread
 *     free(block);
 *
 * ============================================================================================
 * MEMORY MODEL
 * ============================================================================================
 * The engine never allocates. hso_engine_memory_requirements() states exactly how many bytes
 * (and which alignment) the engine needs for a given desc; hso_engine_create() places everything
 * inside that block: engine state, the min/max octree, the half-skewed overlay, the distance
 * templates, transfer-function tables, the optional Euclidean distance map, the job queue and
 * per-worker scratch. One private layout function feeds both calls, so they cannot disagree.
 * A block smaller than required gives HSO_ERROR_OUT_OF_MEMORY and nothing in it is written. The
 * engine never writes beyond the required size even if the block is larger. After
 * hso_engine_destroy() the block belongs to the caller again.
 *
 * The voxel array is read in place: never copied, never written. It must stay valid and
 * unchanged from hso_engine_create() until hso_engine_destroy() (the acceleration structures are
 * built from it at creation; changing voxels means creating a new engine). Transfer-function
 * tables passed to hso_engine_set_transfer_function() are copied; the caller may free them on
 * return. Images are written only inside width x height pixels of the caller's buffer.
 *
 * ============================================================================================
 * THREADING
 * ============================================================================================
 * hso_engine_create() starts worker_count - 1 threads (default 2 workers: the calling thread plus
 * one). They are the only threads the engine ever creates; rendering and transfer-function
 * updates run on them and on the calling thread, which is worker 0. Work is split into 16x16
 * pixel tiles handed out by an atomic counter; the image is bit-identical for any worker count
 * and any schedule. Calls on one engine must not overlap: a call that finds the engine busy with
 * another call returns HSO_ERROR_BUSY and changes nothing. Different engines are fully
 * independent (there is no global state), so two engines may render at once on two threads.
 *
 * ============================================================================================
 * SIMD
 * ============================================================================================
 * Sampling (trilinear filter, classification, shading), the octree traversals and ray set-up
 * run on 16 lanes with AVX-512, 8 with AVX2, or one at a time: the scalar reference, and the only
 * level on CPUs without AVX2 (hso_engine_desc.simd; the default is the widest level the CPU and
 * the operating system support and the build has: CMake's HSO_SIMD_LEVELS lists the kernels
 * built besides the scalar one, and a level left out is refused as one the CPU lacks). Every level computes, lane by lane, the scalar level's float
 * operations in its order, so every level gives the same image bit for bit and the same
 * counters. The library is built for baseline x86-64; only its kernels are compiled for AVX2
 * and AVX-512, and they run only where CPUID says so. No level reads a byte outside the voxel
 * array (from the first voxel to the last voxel's last byte), whatever its shape and strides.
 *
 * ============================================================================================
 * ERRORS
 * ============================================================================================
 * Every fallible call returns an hso_status: HSO_OK (0) or a negative error code;
 * hso_status_string() names each one. Out-parameters are cleared on failure. The library never
 * aborts or throws on caller error.
 *
 * ============================================================================================
 * COORDINATES
 * ============================================================================================
 * Voxel (i, j, k) sits at (i * spacing[0], j * spacing[1], k * spacing[2]) in the volume's
 * frame and stands for the cube of side spacing centred there, so the volume occupies the box
 * [-0.5 * spacing, (dims - 0.5) * spacing] on each axis. Inside that box the scalar field is
 * the trilinear interpolation of the voxel values, clamped to the edge voxels near the faces.
 * The volume frame sits in the world as the volume desc's direction and origin say (by default
 * they coincide: see ORIENTATION); cameras and clip planes are given in world units. Image row 0 is the top of the image; the camera's
 * up vector points up in the image and the camera's right (forward x up) points right.
 *
 * A ray starts at its camera (or image plane, for orthographic views) and samples the volume
 * at t_k = t_entry + k * step, k = 0, 1, 2, ..., where t_entry is where it enters the volume box
 * (0 if it starts inside; plus a per-pixel fraction of a step with hso_render_desc.jitter) and
 * t is measured in "reference voxels": the smallest of the three
 * spacings. The transfer function's opacity is per reference voxel; each sample's opacity is
 * corrected for the step as 1 - (1 - alpha)^step. Clip planes and the crop box keep the points
 * of this lattice inside them (CLIPPING). Every accelerator takes exactly the samples of this
 * lattice whose opacity can be non-zero (for MIP and MinIP: that can beat the ray's extreme, see
 * PROJECTIONS), so every accelerator produces the same image, bit for bit, as HSO_ACCEL_NONE.
 *
 * ============================================================================================
 * FLOAT VOXELS (HSO_VOXEL_FLOAT32)
 * ============================================================================================
 * A sample is the trilinear blend above in IEEE float arithmetic, a + t * (b - a) per axis,
 * with every voxel taken as it is (no clamping, no substitution), so it is the same at every
 * SIMD level and with every accelerator. Non-finite values then follow IEEE rules and are
 * classified without traps or undefined behaviour:
 *   - a NaN sample classifies as the transfer function's first entry, like any scalar at or
 *     below window_lo (table position (NaN - lo) * scale clamps to 0). A blend that reads a NaN
 *     voxel is NaN, whatever its weight (a + 0 * (NaN - a) is NaN); so is an infinite voxel at
 *     weight 0 (0 * inf) and any blend of two infinite voxels (inf - inf), so a region of inf
 *     voxels renders like NaN. Give entry 0 zero opacity (the usual choice) and NaN voxels are
 *     holes: no colour, and the accelerators skip them;
 *   - a +inf sample classifies as the last entry, a -inf sample as the first: like scalars
 *     beyond the window's ends;
 *   - finite voxels whose blend overflows (a range wider than FLT_MAX, e.g. -3e38 next to 3e38)
 *     give +-inf or NaN samples by the same rules.
 * hso_engine_info.value_min / value_max are the least and greatest finite voxels (0 and 0 when
 * there is none). The octrees quantise finite values onto 254 bins spanning [value_min,
 * value_max] (a span of 0 counts as 1), in double arithmetic; one more bin stands for the
 * samples classified as the first entry (NaN, -inf) and one for the last (+inf). An octant's
 * bins hold every value a sample inside it can take: its finite voxels' bins widened by the
 * float rounding of the blend, the first-entry bin when it holds a NaN or -inf voxel, both end
 * bins when it holds +inf or finite values of magnitude or spread 2^126 and beyond (where the
 * blend may overflow). So skipping stays exact: every accelerator still equals HSO_ACCEL_NONE
 * bit for bit, with the same counters. With pre-integration a segment is classified from its
 * two scalars by the same clamping (a NaN end counts as window_lo). MIP and MinIP never take a
 * NaN sample as the extreme (it counts as the end of the window that cannot win), while +inf
 * (MIP) and -inf (MinIP) reach the end of the window and end the ray there (PROJECTIONS).
 */
#ifndef HSO_HSO_H
#define HSO_HSO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HSO_VERSION_MAJOR 0
#define HSO_VERSION_MINOR 6
#define HSO_VERSION_PATCH 0
/* One number that grows with every release: major * 10000 + minor * 100 + patch. */
#define HSO_VERSION (HSO_VERSION_MAJOR * 10000 + HSO_VERSION_MINOR * 100 + HSO_VERSION_PATCH)

/* Limits the API enforces. */
#define HSO_MAX_DIM 65535u                 /* per volume axis */
#define HSO_MAX_IMAGE_DIM 16384u           /* per image axis */
#define HSO_MAX_TRANSFER_FUNCTION_ENTRIES 4096u
#define HSO_MAX_WORKERS 8u
#define HSO_MAX_OCTREE_LEVELS 16u
#define HSO_DEFAULT_OCTREE_LEVELS 6u       /* the paper's maximum level */
/* A traversal hands the sampler runs of consecutive lattice points, merging visible leaves
   until a run holds at least HSO_RUN_POINTS points: a ray's first run, and every later one while
   the ray's opacity is still 0. Once the ray has composited some opacity without terminating, it
   is crossing translucent matter, where fewer, longer runs cost less: then HSO_LONG_RUN_POINTS.
   So the traversal may look up to HSO_LONG_RUN_POINTS points past the point where a ray
   terminates (see hso_render_stats.node_visits); the rule is the same at every SIMD level. */
#define HSO_RUN_POINTS 16u
#define HSO_LONG_RUN_POINTS 64u
#define HSO_MAX_CLIP_PLANES 6u          /* hso_render_desc.clip_planes */

/* ------------------------------------------------------------------------------------------ */
/* Status codes                                                                               */
/* ------------------------------------------------------------------------------------------ */

typedef enum hso_status {
    HSO_OK = 0,
    HSO_ERROR_NULL_POINTER = -1,          /* a required pointer argument is NULL */
    HSO_ERROR_INVALID_ARGUMENT = -2,      /* a value is NaN, infinite or out of its range */
    HSO_ERROR_INVALID_ENUM = -3,          /* an enum field holds no listed value */
    HSO_ERROR_INVALID_DIMS = -4,          /* a volume dim is 0 or above HSO_MAX_DIM */
    HSO_ERROR_INVALID_SPACING = -5,       /* a spacing is negative, NaN or infinite */
    HSO_ERROR_INVALID_STRIDE = -6,        /* a volume or image stride is too small or misaligned */
    HSO_ERROR_SIZE_OVERFLOW = -7,         /* a size computation overflows size_t */
    HSO_ERROR_OUT_OF_MEMORY = -8,         /* the caller's block is smaller than required */
    HSO_ERROR_MISALIGNED = -9,            /* the caller's block is not aligned as required */
    HSO_ERROR_INVALID_TRANSFER_FUNCTION = -10, /* bad entry count, window or table values */
    HSO_ERROR_NO_TRANSFER_FUNCTION = -11, /* hso_render before any hso_engine_set_transfer_function */
    HSO_ERROR_INVALID_CAMERA = -12,       /* camera position == target, up parallel to the view... */
    HSO_ERROR_INVALID_IMAGE = -13,        /* image size 0 or above HSO_MAX_IMAGE_DIM, bad stride */
    HSO_ERROR_NOT_BUILT = -14,            /* the accelerator asks for a structure the desc left out */
    HSO_ERROR_BUSY = -15,                 /* another call is running on this engine */
    HSO_ERROR_THREAD = -16,               /* the operating system refused to start the worker */
    HSO_ERROR_SIMD_UNSUPPORTED = -17,     /* the desc forces a SIMD level this CPU (or build) lacks */
    HSO_ERROR_OVERLAP = -18,              /* two buffers overlap: block and voxels, image and block,
                                             image and voxels, transfer-function table and block */
    HSO_ERROR_BLOCK_IN_USE = -19,         /* create on a block that holds a live engine */
    HSO_ERROR_CANCELLED = -20,            /* the caller's cancel flag stopped the render */
    HSO_ERROR_WORK_LIMIT = -21,           /* the render needed more than max_samples samples */
    HSO_ERROR_INVALID_ORIENTATION = -22,  /* a volume direction matrix that is not orthonormal,
                                             or a non-finite direction or origin */
    HSO_ERROR_INVALID_BRICK = -23,        /* a brick outside its global volume, owning voxels it
                                             does not hold, or without its ghost layer; a
                                             shaded render of a brick with only one; brick
                                             fields set with global_dims 0 */
    HSO_STATUS_FORCE_32 = 0x7fffffff
} hso_status;

/* A static English string for any value (unknown values give "unknown status"). Never NULL. */
const char *hso_status_string(hso_status status);

/* HSO_VERSION of the compiled library (compare with the header's HSO_VERSION). */
uint32_t hso_version(void);

/* ------------------------------------------------------------------------------------------ */
/* Enums (0 always means "default"; every enum is pinned to 32 bits)                          */
/* ------------------------------------------------------------------------------------------ */

typedef enum hso_voxel_type {
    HSO_VOXEL_DEFAULT = 0,  /* = HSO_VOXEL_UINT8 */
    HSO_VOXEL_UINT8 = 1,
    HSO_VOXEL_UINT16 = 2,   /* native byte order */
    HSO_VOXEL_INT16 = 3,    /* native byte order, e.g. CT in Hounsfield units */
    HSO_VOXEL_FLOAT32 = 4,  /* IEEE 754 binary32, native byte order; voxels, row and slice
                               strides 4-byte aligned. NaN and +-inf allowed: see FLOAT VOXELS */
    HSO_VOXEL_FORCE_32 = 0x7fffffff
} hso_voxel_type;

typedef enum hso_projection {
    HSO_PROJECTION_DEFAULT = 0,     /* = HSO_PROJECTION_PERSPECTIVE */
    HSO_PROJECTION_PERSPECTIVE = 1,
    HSO_PROJECTION_ORTHOGRAPHIC = 2,
    HSO_PROJECTION_FORCE_32 = 0x7fffffff
} hso_projection;

typedef enum hso_pixel_format {
    HSO_FORMAT_DEFAULT = 0,   /* = HSO_FORMAT_RGBA8 */
    HSO_FORMAT_RGBA8 = 1,     /* 4 x uint8, premultiplied alpha, value = round(255 * clamp(x, 0, 1)) */
    HSO_FORMAT_RGBA32F = 2,   /* 4 x float, premultiplied alpha; buffer 4-byte aligned */
    HSO_FORMAT_FORCE_32 = 0x7fffffff
} hso_pixel_format;

typedef enum hso_shading {
    HSO_SHADING_DEFAULT = 0,  /* = HSO_SHADING_NONE */
    HSO_SHADING_NONE = 1,     /* emission-absorption with the transfer function's colour */
    HSO_SHADING_PHONG = 2,    /* Blinn-Phong headlight on the central-difference gradient */
    HSO_SHADING_FORCE_32 = 0x7fffffff
} hso_shading;

/* Empty-space skipping. All of them give the same image as HSO_ACCEL_NONE, bit for bit. */
typedef enum hso_accelerator {
    HSO_ACCEL_DEFAULT = 0,        /* = HSO_ACCEL_OCTREE with exact leaps: the fastest in most of
                                     the scenes measured (docs/DESIGN.md, docs/BENCHMARKS.md).
                                     For MIP and MinIP: the octree when a third or more of the
                                     volume's level-3 octants lie wholly beyond the window's low
                                     (MIP) or high (MinIP) end, which rays skip from their first
                                     point; else HSO_ACCEL_NONE, as in dense data the traversal
                                     costs more than it saves (see PROJECTIONS) */
    HSO_ACCEL_NONE = 1,           /* sample every lattice point */
    HSO_ACCEL_OCTREE = 2,         /* conventional min/max octree C (the paper's method B) */
    HSO_ACCEL_HALF_SKEWED = 3,    /* C plus the half-skewed overlay H (the paper's method C) */
    HSO_ACCEL_DISTANCE_MAP = 4,   /* Euclidean distance map (method A); needs build_distance_map */
    HSO_ACCEL_FORCE_32 = 0x7fffffff
} hso_accelerator;

/* The instruction set the sampling core runs on. Every level gives the same image, bit for bit,
   and the same counters (hso_render_stats); only the speed differs. The level is fixed when
   the engine is created. */
typedef enum hso_simd {
    HSO_SIMD_AUTO = 0,       /* the widest level this CPU (and build) has */
    HSO_SIMD_SCALAR = 1,     /* one lattice point at a time: the reference, on every CPU */
    HSO_SIMD_AVX2 = 2,       /* 8 lattice points along a ray at a time (x86-64 with AVX2) */
    HSO_SIMD_AVX512 = 3,     /* 16 at a time (AVX-512 F, BW, VL and DQ) */
    HSO_SIMD_FORCE_32 = 0x7fffffff
} hso_simd;

/* What a ray makes of its samples. */
typedef enum hso_mode {
    HSO_MODE_DEFAULT = 0,    /* = HSO_MODE_COMPOSITE */
    HSO_MODE_COMPOSITE = 1,  /* emission-absorption, front to back (the transfer function's
                                colour and step-corrected opacity per sample) */
    HSO_MODE_MIP = 2,        /* maximum intensity projection: see PROJECTIONS below */
    HSO_MODE_MINIP = 3,      /* minimum intensity projection */
    HSO_MODE_FORCE_32 = 0x7fffffff
} hso_mode;

/* How far a ray leaps over a transparent octant (octree accelerators only). */
typedef enum hso_leap {
    HSO_LEAP_DEFAULT = 0,    /* = HSO_LEAP_EXACT */
    HSO_LEAP_TEMPLATE = 1,   /* the paper's distance template: distance to the octant's boundary */
    HSO_LEAP_EXACT = 2,      /* the ray's exit distance from the octant box */
    HSO_LEAP_FORCE_32 = 0x7fffffff
} hso_leap;

/* At which octree level a ray resumes after a leap (the paper leaves this open). */
typedef enum hso_resume {
    HSO_RESUME_DEFAULT = 0,  /* = HSO_RESUME_HIGHEST where it applies, else HSO_RESUME_UP_ONE:
                                the fastest measured (docs/DESIGN.md "Choosing the defaults") */
    HSO_RESUME_TOP = 1,      /* restart at the top level after every leap and sample */
    HSO_RESUME_STAY = 2,     /* stay at the level of the leap (never climbs back up) */
    HSO_RESUME_UP_ONE = 3,   /* one level above the leap; stay at the leaf after a sample */
    HSO_RESUME_CLIMB = 4,    /* climb while the parent at the new position is transparent */
    HSO_RESUME_HIGHEST = 5,  /* at every lattice point, the largest transparent octant of C
                                holding it, read in one load from a byte per leaf that each
                                transfer-function change rebuilds (one node visit a point; with
                                pre-integration, which has its own bytes, two where the point is
                                transparent); where the point is not transparent, the largest
                                octant with no transparent leaf, whose points join the run in one
                                step (up to the run's length, so runs may split differently from
                                the other resumes'). For the conventional octree with exact leaps
                                and compositing (plain, labels or pre-integrated); elsewhere it is
                                HSO_RESUME_UP_ONE */
    HSO_RESUME_FORCE_32 = 0x7fffffff
} hso_resume;

/* ------------------------------------------------------------------------------------------ */
/* Engine creation                                                                            */
/* ------------------------------------------------------------------------------------------ */

typedef struct hso_volume_desc {
    const void *voxels;      /* required; x varies fastest; read only; must outlive the engine */
    hso_voxel_type type;     /* 0 = uint8 */
    uint32_t dims[3];        /* each 1 .. HSO_MAX_DIM */
    float spacing[3];        /* world size of a voxel per axis; 0 = 1; otherwise finite and > 0,
                                the largest at most 1000x the smallest */
    size_t row_stride;       /* bytes from (x, y, z) to (x, y + 1, z); 0 = dims[0] * voxel size */
    size_t slice_stride;     /* bytes from (x, y, z) to (x, y, z + 1); 0 = dims[1] * row stride */
    float direction[9];      /* index-to-world directions, row-major 3 x 3 as in ITK and VTK:
                                column a (direction[a], direction[3 + a], direction[6 + a]) is
                                the world direction of index axis a. All 0 = identity. Else
                                finite, unit columns at right angles (a rotation or a
                                reflection) to within 1e-3: see ORIENTATION */
    float origin[3];         /* world position of voxel (0, 0, 0); 0 = the world origin */
    /* BRICKS (below): all 0 = these voxels are the whole volume (global_dims 0 with any other
       brick field set is HSO_ERROR_INVALID_BRICK: the brick would be ignored). */
    uint32_t global_dims[3];   /* the whole volume's dims, each 1 .. HSO_MAX_DIM */
    uint32_t brick_offset[3];  /* global index of this array's voxel (0, 0, 0) */
    uint32_t owned_first[3];   /* the global voxels this brick renders: first .. end - 1 per axis */
    uint32_t owned_end[3];
} hso_volume_desc;
/* Strides must be multiples of the voxel size, and voxels aligned to the voxel size. */
/* BRICKS (sort-last rendering of a volume too large for one engine). An engine may hold one
   brick of a larger volume: its voxels are global voxels brick_offset .. brick_offset + dims - 1,
   of which it owns owned_first .. owned_end - 1 per axis; the rest are ghost voxels, read by the
   filter but never rendered by this brick. Give at least one ghost layer beyond the owned voxels
   on every side that is not a face of the global volume (two with shading, whose gradients read
   one voxel further: hso_render refuses HSO_SHADING_PHONG on a brick with one);
   HSO_ERROR_INVALID_BRICK otherwise. direction, origin and the camera are
   those of the global volume (voxel 0 is global voxel 0), so every brick sees the same rays. A
   brick renders the points of each ray's global lattice (the whole volume's: t_entry on the
   global box, jitter and clipping included) that lie in the half-open box it owns, [first - 0.5,
   end - 0.5) per axis in global index space (closed where end is the global dims), so bricks that
   tile the volume share out every lattice point exactly once: the lattice_points of the bricks
   add up to the whole volume's. Each pixel holds the brick's premultiplied RGBA over the
   background (give 0 to composite): compositing the bricks' images front to back in visibility
   order, C = C_front + (1 - alpha_front) C_back, gives the whole volume's image up to float
   rounding (docs/DESIGN.md "Bricks"), exactly so in its lattice points with termination_opacity
   1 (early termination happens per brick, on the brick's own opacity). Projections and
   pre-integration with a brick give HSO_ERROR_INVALID_ARGUMENT (a segment or an extreme spans
   bricks). The crop box is in global voxels. */
/* ORIENTATION. Voxel (i, j, k) sits at world position origin + D * (i * spacing[0], j *
   spacing[1], k * spacing[2]), D the direction matrix (identity by default): the index-to-world
   matrix of NIfTI, NRRD, MetaImage and DICOM files, split into direction cosines, spacing and
   origin. Cameras and clip planes are given in that world. The engine renders in the volume's
   own frame (COORDINATES) and maps the camera there with D's transpose (D taken as orthonormal),
   so a volume stored flipped or with its axes permuted, given the matching direction and origin,
   renders the same picture (up to the float rounding of the trilinear blend, which runs in the
   other order). The world is whatever the caller's is; hso's tools use patient LPS (DICOM's:
   +x left, +y posterior, +z superior). With D the identity and origin 0 (the default) world and
   volume frame are one, bit for bit. A direction matrix with a non-finite entry, a column whose
   length differs from 1 by more than 1e-3 or two columns whose dot product exceeds 1e-3 in
   magnitude, or a non-finite origin, gives HSO_ERROR_INVALID_ORIENTATION. */

typedef struct hso_engine_desc {
    hso_volume_desc volume;
    uint32_t worker_count;       /* 0 = 2; 1 .. HSO_MAX_WORKERS; the calling thread is worker 0 */
    uint32_t octree_levels;      /* 0 = HSO_DEFAULT_OCTREE_LEVELS; 1 .. HSO_MAX_OCTREE_LEVELS; the
                                    leaf level is 1 (octants 2 cells wide); level l is 2^l wide.
                                    Levels above the one that covers the volume are not built. */
    uint32_t build_distance_map; /* 0 = no; 1 = also build the Euclidean distance map (about
                                    3 bytes per voxel, 4 with preintegration, which keeps a map
                                    of its own; rebuilt by every transfer-function change) */
    hso_simd simd;               /* 0 = the widest level the CPU has; a level the CPU lacks gives
                                    HSO_ERROR_SIMD_UNSUPPORTED (from the memory query too) */
    uint32_t preintegration;     /* 0 = no; 1 = also keep the pre-integration table (1 MiB, in
                                    transfer_function_bytes) so renders may ask for
                                    hso_render_desc.preintegrate: see PRE-INTEGRATION below */
} hso_engine_desc;

typedef struct hso_memory_requirements {
    size_t size;                 /* bytes the engine needs: pass at least this to create */
    size_t alignment;            /* the block's required alignment (a power of two) */
    /* Parts of size, for reports. They do not add up to size exactly (alignment padding). */
    size_t octree_bytes;         /* conventional octree C, all levels */
    size_t half_skewed_bytes;    /* half-skewed overlay H, all levels */
    size_t template_bytes;       /* distance templates */
    size_t transfer_function_bytes; /* the tables a transfer-function change rebuilds, among
                                    them a byte per octant of C (HSO_RESUME_HIGHEST; two with
                                    preintegration) */
    size_t distance_map_bytes;   /* map plus its build scratch; 0 unless build_distance_map */
    size_t scratch_bytes;        /* per-worker scratch and the job system */
} hso_memory_requirements;

typedef struct hso_engine hso_engine;  /* opaque; lives inside the caller's block */

/* Validates desc and states the memory the engine needs. Does not read the voxels.
   Returns HSO_OK, HSO_ERROR_NULL_POINTER, HSO_ERROR_INVALID_* or HSO_ERROR_SIZE_OVERFLOW.
   *out is zeroed on failure. Thread safe. */
hso_status hso_engine_memory_requirements(const hso_engine_desc *desc,
                                          hso_memory_requirements *out);

/* Builds an engine inside memory[0 .. required size): validates desc, checks size and alignment
   (nothing is written if they fall short), starts the worker thread(s) and builds the octrees
   (and their min/max range) from the voxels on all workers. *out_engine is NULL on failure.
   The engine has no transfer function yet: set one before rendering. A block whose required
   bytes overlap the voxels (from the first voxel to the last voxel's last byte) gives
   HSO_ERROR_OVERLAP, and a block that starts with a live engine (created and not destroyed)
   HSO_ERROR_BLOCK_IN_USE; nothing is written then. (A live engine elsewhere inside the block
   cannot be seen: the library keeps no global list of engines.) */
hso_status hso_engine_create(const hso_engine_desc *desc, void *memory, size_t memory_size,
                             hso_engine **out_engine);

/* Stops and joins the worker threads. The block is the caller's again. NULL is a no-op.
   Must not overlap another call on the same engine. */
void hso_engine_destroy(hso_engine *engine);

/* ------------------------------------------------------------------------------------------ */
/* Transfer function                                                                          */
/* ------------------------------------------------------------------------------------------ */

typedef struct hso_transfer_function_desc {
    const float *rgba;       /* entry_count x (r, g, b, alpha), each finite and in [0, 1];
                                colour is not premultiplied; alpha is opacity per reference voxel */
    uint32_t entry_count;    /* 1 .. HSO_MAX_TRANSFER_FUNCTION_ENTRIES */
    float window_lo;         /* scalar (in voxel units) that maps to entry 0 */
    float window_hi;         /* scalar that maps to entry entry_count - 1; must be > window_lo */
    uint32_t labels;         /* 0 = a scalar transfer function over the window (below);
                                1 = a label table: see LABEL MAPS; other values give
                                HSO_ERROR_INVALID_TRANSFER_FUNCTION */
} hso_transfer_function_desc;
/* A scalar s maps to the table position (s - lo) / (hi - lo) * (entry_count - 1), clamped to the
   table, and entries are interpolated linearly. Values outside the window take the end entries. */
/* LABEL MAPS (labels = 1). The volume holds integer labels (a segmentation, an atlas) and entry v
   of the table is the colour and opacity (per reference voxel, step-corrected like any sample)
   of the voxels whose value is exactly v, v = 0 .. entry_count - 1; the window is ignored (not
   validated). Every other value (negative, entry_count and above, a float voxel that is not a
   whole number, NaN, +-inf) is transparent. Labels are never interpolated: each lattice point
   takes the value of its nearest voxel, per axis index round(p) = floor(p + 1/2) (ties go up)
   clamped to [0, dims - 1], computed exactly, at every SIMD level; that voxel is always one of
   the 8 a trilinear sample at p would blend, so no label appears that is not among them.
   HSO_SHADING_PHONG lights the point with the normal of its own label's boundary: the gradient
   (central differences, one voxel apart, as for scalars) of the trilinear blend of the indicator
   field [voxel == label]. So the boundary between any two labels is lit, whatever their
   numbers; where that gradient is zero (inside a region of one label, more than a voxel from its
   edge) the point is lit as if it faced the eye (ambient + diffuse, no highlight), like a flat
   scalar field. The octrees skip an octant only when every whole value its 8-bit bins can hold
   is transparent in the table, and the distance map is built from the same transparency, so
   every accelerator equals HSO_ACCEL_NONE bit for bit, with the same counters. A label table
   with HSO_MODE_MIP, HSO_MODE_MINIP or preintegrate = 1 makes hso_render return
   HSO_ERROR_INVALID_ARGUMENT (there is no order or blend of labels to project or integrate). */

/* Copies the table into the engine and bakes what depends on it: the "is this value range fully
   transparent" table the octrees consult (O(table), no octree is rebuilt) and, when the engine
   has one, the Euclidean distance map (rebuilt on all workers). Allocates nothing. A table inside
   the engine's block gives HSO_ERROR_OVERLAP. On failure the previous transfer function stays in
   force. */
hso_status hso_engine_set_transfer_function(hso_engine *engine,
                                            const hso_transfer_function_desc *tf);

/* ------------------------------------------------------------------------------------------ */
/* Rendering                                                                                  */
/* ------------------------------------------------------------------------------------------ */

typedef struct hso_camera {
    hso_projection projection;  /* 0 = perspective */
    float position[3];          /* world units; a perspective ray starts here */
    float target[3];            /* the point at the image centre */
    float up[3];                /* 0,0,0 = world +y (or +z when the view runs along y) */
    float fov_y_degrees;        /* perspective: full vertical field of view; 0 = 30; (0, 179] */
    float view_height;          /* orthographic: world height of the image; 0 = the volume's
                                   bounding-box diagonal. Rays start on the plane through
                                   position perpendicular to the view direction. */
} hso_camera;
/* A camera whose position, target and up are all zero is the default camera: perspective (or the
   given projection), looking at the volume centre from 1.5 bounding-box diagonals away along
   world -z, so the whole volume is in view. */

typedef struct hso_render_desc {
    hso_camera camera;
    float step;                  /* sample spacing in reference voxels; 0 = 0.5; [1/1024, 64] */
    float termination_opacity;   /* early ray termination; 0 = 0.99; (0, 1]; 1 = only when opaque */
    float background[4];         /* premultiplied RGBA composited behind the volume; default 0 */
    hso_shading shading;         /* 0 = none */
    hso_accelerator accelerator; /* 0 = the conventional octree (see hso_accelerator) */
    hso_leap leap;               /* 0 = exact exit distance */
    hso_resume resume;           /* 0 = the accelerator's fastest (see hso_resume) */
    uint32_t jitter;             /* 0 = off; 1 = start each ray's lattice a per-pixel fraction of a
                                    step past its entry (a fixed hash of the pixel), which turns
                                    the rings a sharp transfer function shows into fine noise;
                                    deterministic, so every accelerator still matches */
    const uint32_t *cancel;      /* NULL = none; else a flag the caller may set to non-zero from
                                    any thread, with an atomic store (C11 atomic_store on an
                                    atomic_uint, or __atomic_store_n), to stop the render: see
                                    STOPPING EARLY below */
    uint64_t max_samples;        /* 0 = no limit; else the render stops once it has taken more
                                    than this many samples (hso_render_stats.samples) */
    uint32_t preintegrate;       /* 0 = classify each sample (post-interpolative); 1 = classify
                                    each segment between consecutive samples (pre-integrated,
                                    see PRE-INTEGRATION); needs hso_engine_desc.preintegration,
                                    else HSO_ERROR_NOT_BUILT */
    hso_mode mode;               /* 0 = composite; MIP and MinIP: see PROJECTIONS */
    uint32_t clip_plane_count;   /* 0 .. HSO_MAX_CLIP_PLANES: see CLIPPING */
    float clip_planes[HSO_MAX_CLIP_PLANES][4];  /* (nx, ny, nz, d): keeps world points p with
                                    nx * p.x + ny * p.y + nz * p.z + d >= 0 */
    uint32_t crop;               /* 0 = no; 1 = keep only the voxels in crop_box */
    uint32_t crop_box[6];        /* first and last voxel kept per axis, inclusive:
                                    x0, x1, y0, y1, z0, z1 with x0 <= x1 < dims[0] ... */
} hso_render_desc;
/* PROJECTIONS. HSO_MODE_MIP keeps the largest sample of a ray's lattice, HSO_MODE_MINIP the
   smallest, each sample first clamped to the transfer function's window [window_lo, window_hi]
   (values outside it classify as the end entries anyway) and, for MIP, to at most the voxels'
   largest value (for MinIP at least their smallest), then rounded down (MIP; up for MinIP) to a
   grid of g voxel units: g is the smallest power of two above twice the float rounding a
   trilinear sample can carry at the voxels' magnitude (1/2048 for uint8 data, 1/128 for int16
   CT values, 1/8 for the full uint16 range), so that an octant whose voxels tie with the extreme
   can be skipped exactly. The pixel is the transfer function at that
   value: its colour premultiplied by its opacity as given (per reference voxel, not corrected for
   the step), composited over the background. A ray that crosses the volume starts from the
   window's low end (MIP) or high end (MinIP), so a ray whose samples all lie below (above) the
   window shows the first (last) entry. Early termination: a ray stops at the first sample that
   reaches the end of its clamp range (nothing after it could change the pixel);
   termination_opacity is not used. The octrees skip an octant whose values cannot exceed (MIP) or
   undercut (MinIP) the ray's extreme so far, by a margin that covers float rounding, so every
   octree accelerator and leap equals HSO_ACCEL_NONE bit for bit. HSO_ACCEL_DISTANCE_MAP (built
   from the transfer function's transparency, which a projection ignores) samples every point,
   like HSO_ACCEL_NONE. Projections take no shading and no pre-integration: HSO_SHADING_PHONG or
   preintegrate = 1 with a projection gives HSO_ERROR_INVALID_ARGUMENT. */
/* CLIPPING. The clip planes (world space, see COORDINATES) and the crop box (the cubes of the
   voxels it keeps: [x0 - 0.5, x1 + 0.5] x ... in index space) cut each ray to the part of its
   lattice that lies in every kept region; nothing outside is sampled or counted (it is not part
   of hso_render_stats.lattice_points). The lattice itself does not move: a clipped ray samples
   the points of the unclipped ray's lattice t_k = t_entry + k * step that fall inside, so moving
   a plane changes nothing where the volume is still in view. Gradients for shading still read
   the voxels beyond a cut, so a cut face is lit by the data behind it. Every accelerator equals
   HSO_ACCEL_NONE with the same clipping, bit for bit. A plane with a zero or non-finite normal
   or a non-finite d, more than HSO_MAX_CLIP_PLANES planes, crop not 0 or 1, or a crop box beyond
   the volume or with a first voxel after the last give HSO_ERROR_INVALID_ARGUMENT. */
/* STOPPING EARLY. Workers look at the cancel flag and the sample count before each ray, so a
   render stops within one ray per worker of the flag being set (a ray takes at most its box
   chord / step samples). A stopped render returns HSO_ERROR_CANCELLED or HSO_ERROR_WORK_LIMIT,
   zeroes *stats and leaves every pixel of the image holding the background (what a render of an
   empty volume gives), whatever had been traced: what it writes never depends on timing.
   HSO_ERROR_WORK_LIMIT is itself deterministic: it is returned exactly when the whole render
   would take more than max_samples samples, for any worker count and schedule. A flag already
   set when hso_render is called stops it before any ray; a flag set while the last rays finish
   may be seen too late, and the render then completes and returns HSO_OK. The flag is only
   read, never cleared: clear it before the next render. Stopping allocates nothing. */
/* PRE-INTEGRATION (Engel, Kraus & Ertl 2001). The segment between lattice points k and k + 1 is
   classified from the pair of their scalars (s_k, s_k+1), assuming the scalar runs linearly
   between them: its colour and opacity are the emission-absorption integral of the transfer
   function along that linear run over one step, so a thin feature of the transfer function that
   falls between two samples still counts, and a sharp function shows no wood-grain rings at a
   coarse step. The integrals come from a 2D table over a grid of at most 256 scalars spanning
   the transfer function's window (its own entries when it has 256 or fewer, else 256 points of
   the function, the cells between them keeping its optical depth exactly), interpolated
   bilinearly, so at a fine step it converges to plain classification; it is rebuilt when
   the transfer function or the step changes (about 15 ms, on the calling thread).
   With shading, a segment is lit by the gradient at its back point. A ray with n lattice points
   has n - 1 segments; the lattice, the accelerators, jitter and early termination are as
   without pre-integration (termination happens after a segment; the segment's front point is
   the one hso_render_stats counts as terminating the ray).
   Every accelerator still equals HSO_ACCEL_NONE bit for bit: a segment is zero exactly when the
   transfer function is transparent over the whole scalar range between its two ends. The
   accelerators composite the segment at each end of what they sample; the octrees also sample
   a skipped point whose values lie in another transparent interval of scalars than the
   skipped point before it, and the distance map skips only the one interval that covers most
   of the volume (when the function has several). */

typedef struct hso_image {
    void *pixels;                /* required; written only in width x height pixels */
    uint32_t width, height;      /* each 1 .. HSO_MAX_IMAGE_DIM */
    size_t row_stride;           /* bytes between rows; 0 = width * pixel size; a multiple of 4 */
    hso_pixel_format format;     /* 0 = RGBA8 */
} hso_image;

/* Deterministic counters of one render: identical for any worker count, schedule and SIMD
   level. Every traversal hands the sampler runs of consecutive lattice points; the sampler takes
   them W points at a time but counts only what the one-point-at-a-time reference does. */
typedef struct hso_render_stats {
    uint64_t rays;               /* width * height */
    uint64_t rays_hit;           /* rays that cross the volume box (and keep a lattice point
                                    after clipping) */
    uint64_t lattice_points;     /* lattice points inside the box (and the clip region), up to
                                    and including the one that terminated the ray */
    uint64_t samples;            /* lattice points sampled, classified and composited in ray
                                    order, up to and including the terminating one (points of zero
                                    opacity included: they composite to nothing). Lanes a SIMD
                                    level computes past the terminating point are not counted */
    uint64_t node_visits;        /* octant transparency tests (C and H each count; DM lookups
                                    too). A run is sampled once the traversal has found where it
                                    ends, so a terminated ray may count tests at up to
                                    HSO_LONG_RUN_POINTS positions past its terminating point */
    uint64_t level_shifts_down;  /* descents to a child level */
    uint64_t level_shifts_up;    /* climbs to a parent level */
    uint64_t leaps;              /* leaps over transparent space, before termination */
    uint64_t skipped;            /* lattice points leapt over without sampling, before
                                    termination: samples + skipped == lattice_points */
    uint64_t runs;               /* runs of consecutive lattice points the traversals handed the
                                    sampler (consecutive visible leaves merge into one run) */
    uint64_t terminated;         /* rays stopped by early ray termination */
    uint64_t nanoseconds;        /* wall time of the render (the only non-deterministic field) */
} hso_render_stats;

/* Renders one image. stats may be NULL. Requires a transfer function. Allocates nothing and
   creates no thread; runs on the engine's workers, the calling thread included. Returns
   HSO_ERROR_INVALID_CAMERA for a degenerate camera, HSO_ERROR_INVALID_IMAGE for a bad image,
   HSO_ERROR_NOT_BUILT for the distance map on an engine without one, HSO_ERROR_OVERLAP for an
   image whose bytes overlap the engine's block or the voxels. On failure nothing is written to
   the image and *stats is zeroed (except for a render stopped early: see STOPPING EARLY). */
hso_status hso_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                      hso_render_stats *stats);

/* ------------------------------------------------------------------------------------------ */
/* Introspection                                                                              */
/* ------------------------------------------------------------------------------------------ */

typedef struct hso_engine_info {
    uint32_t dims[3];
    uint32_t worker_count;
    uint32_t octree_levels;          /* levels actually built (top level included) */
    float value_min, value_max;      /* the voxels' range, in voxel units (float32: the finite
                                        voxels' range, 0 and 0 if none: FLOAT VOXELS) */
    uint64_t octree_nodes;           /* C, all levels */
    uint64_t half_skewed_nodes;      /* H, all levels (levels 2 .. top) */
    size_t memory_size;              /* the required size the engine lives in */
    uint64_t octree_build_ns;        /* wall time to build C at creation */
    uint64_t half_skewed_build_ns;   /* wall time to build H at creation */
    uint64_t transfer_function_ns;   /* last transfer-function bake (tables only) */
    uint64_t distance_map_ns;        /* last distance-map rebuild; 0 without one */
    hso_simd simd;                   /* the level the engine runs (never HSO_SIMD_AUTO) */
    uint32_t simd_lanes;             /* lattice points it samples at a time: 1, 8 or 16 */
} hso_engine_info;

/* Fills *out. Thread safe against nothing else running on the engine. */
hso_status hso_engine_get_info(const hso_engine *engine, hso_engine_info *out);

#ifdef __cplusplus
}
#endif

#endif /* HSO_HSO_H */
