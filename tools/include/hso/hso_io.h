/*
 * hso_io.h — the C convenience layer beside hso.h: the command-line tools' volume readers,
 * transfer-function presets and files, and orbit camera, for C programs that would rather not
 * parse files themselves. C99; link libhso_io.a, then libhso.a, zlib and OpenImageIO
 * (pkg-config hso_io, or find_package(hso COMPONENTS io) and hso::hso_io).
 *
 * This is the tools' layer, not the engine's: unlike libhso.a it allocates (volumes, tables)
 * and depends on zlib and OpenImageIO. Every object it hands out is the caller's until passed
 * to its free function. Every fallible call returns an hso_io_status and, on failure, writes
 * the tools' message (what hso-render prints after "hso-render: ") into an error buffer the
 * caller owns: `error` may be NULL or `error_size` 0 to ignore it; otherwise the message is
 * cut to fit and always NUL-terminated (HSO_IO_ERROR_SIZE bytes hold the messages about
 * ordinary paths; a message naming a very long path is cut). Out-pointers are set to NULL /
 * zero on failure. No C++ exception crosses this interface.
 *
 *     char error[HSO_IO_ERROR_SIZE];
 *     hso_io_volume *volume = NULL;
 *     if (hso_io_read_volume("engine_256x256x128_uint8.raw.gz", NULL, &volume, error, sizeof error))
 *         { fprintf(stderr, "%s\n", error); return 1; }
 *     hso_engine_desc desc = {0};
 *     hso_io_volume_describe(volume, &desc.volume);   // voxels, type, dims, spacing
 *     ... hso_engine_create, then hso_engine_get_info(engine, &info) ...
 *     hso_io_transfer_table *table = NULL;
 *     hso_io_transfer_function(hso_io_default_transfer_function(volume, 0), info.value_min,
 *                              info.value_max, &table, error, sizeof error);
 *     hso_engine_set_transfer_function(engine, &table->desc);
 *     hso_render_desc rd = {0};
 *     hso_io_orbit_camera(volume->dims, volume->spacing, volume->name, 0, 20, 1.5, 30, 0,
 *                         &rd.camera, error, sizeof error);
 *     hso_render(...);
 *     hso_io_transfer_table_free(table);  // after set_transfer_function: the engine copied it
 *     ... hso_engine_destroy ...
 *     hso_io_volume_free(volume);         // after hso_engine_destroy: the engine reads it in place
 *
 * GLOBAL STATE. None the caller can see. Presets are constant tables. The first
 * hso_io_read_volume() switches on the tools' slice-stack reader (a process-wide function
 * pointer, set once under std::call_once); otherwise every call is independent, and calls may
 * run on several threads at once, on different objects.
 */
#ifndef HSO_HSO_IO_H
#define HSO_HSO_IO_H

#include <stddef.h>
#include <stdint.h>

#include <hso/hso.h>

#ifdef __cplusplus
extern "C" {
#endif

/* An error buffer of this many bytes holds the messages (see above). */
#define HSO_IO_ERROR_SIZE 1024u

typedef enum hso_io_status {
    HSO_IO_OK = 0,
    HSO_IO_ERROR_NULL_POINTER = -1,     /* a required pointer argument is NULL */
    HSO_IO_ERROR_INVALID_ARGUMENT = -2, /* what the tools call bad usage (they exit 2): a raw
                                           file whose name gives no dims, options or camera
                                           values outside the ranges hso-render's options take */
    HSO_IO_ERROR_INPUT = -3,            /* a missing, unreadable, malformed, truncated or
                                           oversized file, or a transfer function that is no
                                           preset and no readable file (the tools exit 1) */
    HSO_IO_ERROR_OUT_OF_MEMORY = -4,    /* an allocation failed */
    HSO_IO_STATUS_FORCE_32 = 0x7fffffff
} hso_io_status;

/* A static English string for any value ("unknown status" for unknown ones). Never NULL. */
const char *hso_io_status_string(hso_io_status status);

/* HSO_VERSION of the compiled library (the same number as hso_version()). */
uint32_t hso_io_version(void);

/* ------------------------------------------------------------------------------------------ */
/* Volumes                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* What hso-render's --dims, --type and --spacing say; zero fields leave the file's value.
   Headerless raw files need dims and type here unless their name is NAME_XxYxZ_TYPE.raw[.gz]. */
typedef struct hso_io_read_options {
    uint32_t dims[3];     /* all three 0 = from the file; else each 1 .. HSO_MAX_DIM */
    hso_voxel_type type;  /* 0 = from the file (uint8 for a raw file whose name says nothing) */
    float spacing[3];     /* all three 0 = from the file; else each in [1e-6, 1e6] */
    const char *series;   /* DICOM: which series of a folder holding several (its number in the
                             list the error gives, or its SeriesInstanceUID); NULL = the only one */
} hso_io_read_options;

/* A volume in memory the library allocated. Every field is read-only; free it with
   hso_io_volume_free() (after destroying any engine built on its voxels). */
typedef struct hso_io_volume {
    const char *path;          /* the path it was read from */
    const char *name;          /* dataset name: "engine" for engine_256x256x128_uint8.raw.gz, the
                                  file name for other files (it picks presets and the view
                                  that shows the dataset upright) */
    const char *format;        /* the reader: "raw", "nrrd", "metaimage", "nifti", "slices" or
                                  "dicom" */
    hso_voxel_type type;       /* HSO_VOXEL_UINT8, _UINT16, _INT16 or _FLOAT32 (float files) */
    uint32_t dims[3];
    float spacing[3];
    const void *voxels;        /* dims[0] * dims[1] * dims[2] voxels, x fastest, native byte
                                  order, aligned to the voxel size: ready for hso_volume_desc */
    size_t size_bytes;         /* bytes at voxels: the voxel count times 1, 2 or 4 */
    uint32_t note_count;       /* what the reader changed or ignored (scaling, spacing, ...),
                                  one English sentence each, as hso-render prints them */
    const char *const *notes;
    /* Where the file puts the volume in patient LPS (+x left, +y posterior, +z superior), as
       hso_volume_desc takes them (hso.h, ORIENTATION): NIfTI sform/qform and NRRD spaces turned
       to LPS, MetaImage TransformMatrix/Offset, DICOM orientation and position; the identity
       and 0 when the file says nothing. */
    float direction[9];
    float origin[3];
    int oriented;              /* non-zero when the file gave the orientation */
    void *internal;            /* the library's; do not touch */
} hso_io_volume;

/* Reads the volume at path as the tools do: NRRD (.nrrd/.nhdr), MetaImage (.mha/.mhd), NIfTI-1
   (.nii/.nii.gz/.hdr), a DICOM series (a folder, searched with its subfolders, or one file;
   read by hso-dicom-reader, the tools' GDCM helper process, found beside the program, beside
   this library, at $HSO_DICOM_READER or in the install bin directory), a slice stack (a
   directory or printf pattern of TIFF/PNG slices), else headerless raw voxels, plain or
   gzip-compressed; format by extension, then by content, with the same checks (regular files
   only, size caps, sizes that match). options may be NULL.
   On success *out is a new volume; on failure NULL, with the tools' message in error. */
hso_io_status hso_io_read_volume(const char *path, const hso_io_read_options *options,
                                 hso_io_volume **out, char *error, size_t error_size);

/* Frees a volume and everything it points at. NULL is a no-op. */
void hso_io_volume_free(hso_io_volume *volume);

/* Fills *out (an hso_engine_desc's volume) with the volume's voxels, type, dims, spacing,
   direction and origin, strides 0. Returns HSO_IO_ERROR_NULL_POINTER for a NULL argument. */
hso_io_status hso_io_volume_describe(const hso_io_volume *volume, hso_volume_desc *out);

/* ------------------------------------------------------------------------------------------ */
/* Transfer functions                                                                         */
/* ------------------------------------------------------------------------------------------ */

/* The presets of hso-render --list-presets: index 0 .. count - 1, each a static string; NULL
   past the end. */
uint32_t hso_io_preset_count(void);
const char *hso_io_preset_name(uint32_t index);
const char *hso_io_preset_description(uint32_t index);
/* The data a preset is made for, as --list-presets says it: "CT in HU (int16)", "any uint8
   scan", "cthead (raw CT units)", ... */
const char *hso_io_preset_suits(uint32_t index);

/* The preset hso-render uses for this volume when --tf is not given: the dataset's translucent
   (or, with opaque non-zero, its isosurface-like) preset for the datasets of ../shared/data,
   else "ramp". A static string; never NULL (NULL volume: "ramp"). */
const char *hso_io_default_transfer_function(const hso_io_volume *volume, int opaque);

/* A transfer-function table the library allocated: desc is ready for
   hso_engine_set_transfer_function (which copies it), and lives until
   hso_io_transfer_table_free(). */
typedef struct hso_io_transfer_table {
    hso_transfer_function_desc desc;  /* rgba points into the table's own memory */
    uint32_t note_count;              /* what fitting changed (see below), as hso-render notes it */
    const char *const *notes;
    void *internal;                   /* the library's; do not touch */
} hso_io_transfer_table;

/* Bakes a preset name or a transfer-function file ("scalar r g b a" per line) into a table, as
   hso-render does: with value_lo <= value_hi (pass hso_engine_info's value_min and value_max:
   the range the engine found in the voxels) the table is fitted to those values, so a control
   point far beyond them does not leave the voxels' values one coarse entry (the tools'
   fit_transfer_function); with NaN for either (no range known) it spans the control points.
   4096 entries. On failure *out is NULL and error names the file and line. */
hso_io_status hso_io_transfer_function(const char *preset_or_path, double value_lo, double value_hi,
                                       hso_io_transfer_table **out, char *error, size_t error_size);

/* What hso-render's transfer-function options ask for (zero-initialise, then set what is given):
   tf       --tf: a preset or a transfer-function file; NULL = not given
   opaque   --opaque: the dataset's isosurface-like preset
   colormap --colormap: "grey", "bone", "hot", "viridis", "inferno", "magma" or "plasma"; NULL = none
   window, level  --window W --level L when window > 0 (0 = none): a colormap spans
            L - W/2 .. L + W/2; a tf's control points are moved linearly onto that span
   mode     the render's hso_mode (0 = composite): MIP and MinIP without tf make a grey colormap
   dataset_name  hso_io_volume.name: a dataset of ../shared/data picks its own preset */
typedef struct hso_io_transfer_request {
    const char *tf;
    int opaque;
    const char *colormap;
    double window, level;
    hso_mode mode;
    const char *dataset_name;
} hso_io_transfer_request;

/* hso-render's transfer function for a request: tf (or the dataset's preset, or "ramp") as
   hso_io_transfer_function bakes it; or the colormap over the window, or over [value_lo,
   value_hi] without one (opaque for MIP and MinIP; for compositing transparent at the bottom,
   opacity rising to 0.3 at the top). value_lo and value_hi are the voxels' range
   (hso_engine_info's value_min and value_max), to which the table is fitted. A colormap or a
   window adds a note saying what the function is. Bad requests (an unknown colormap, a colormap
   with tf or opaque, a window of 0 or less given with a level... ) get
   HSO_IO_ERROR_INVALID_ARGUMENT with hso-render's message; a bad file HSO_IO_ERROR_INPUT. */
hso_io_status hso_io_scene_transfer_function(const hso_io_transfer_request *request, double value_lo,
                                             double value_hi, hso_io_transfer_table **out, char *error,
                                             size_t error_size);

/* Frees a table. NULL is a no-op. */
void hso_io_transfer_table_free(hso_io_transfer_table *table);

/* ------------------------------------------------------------------------------------------ */
/* Camera                                                                                     */
/* ------------------------------------------------------------------------------------------ */

/* hso-render's camera: an orbit around the volume centre, azimuth (degrees) about the volume's
   z axis, elevation (degrees) above its x-y plane, distance in bounding-box diagonals, fov_deg
   the perspective's vertical field of view, orthographic non-zero for --ortho (the image is
   then one diagonal high). dataset_name (may be NULL) is hso_io_volume.name: a dataset of
   ../shared/data gets the orbit that shows it upright, as in hso-render (bonsai, teapot and
   cthead are stored lying down: the orbit then turns about their up, not z). The
   ranges are hso-render's options': azimuth and elevation within +-1e6, distance in
   [1e-3, 1e4], fov_deg in [0.01, 179]; dims each 1 .. HSO_MAX_DIM, spacing finite and > 0.
   On failure *out is zeroed. */
hso_io_status hso_io_orbit_camera(const uint32_t dims[3], const float spacing[3],
                                  const char *dataset_name, double azimuth_deg,
                                  double elevation_deg, double distance, double fov_deg,
                                  int orthographic, hso_camera *out, char *error,
                                  size_t error_size);

/* hso-render's camera with --view and --up, for a volume placed in the world by direction and
   origin (hso_io_volume's; NULL = identity and 0): the orbit above turns about the centre of the
   volume's box in the world. view: NULL or "" for the orbit's own base (at azimuth and elevation
   0 the eye lies along world +x, up +z), else "anterior", "posterior", "left", "right",
   "superior" or "inferior": the eye on that side of the patient (LPS), heads up, or anterior up
   from above and below (hso-render --view; it passes elevation 0 unless --elevation is given).
   up: NULL for the view's up, else the image's up (hso-render --up; not along the view). A
   dataset's upright orbit applies only when view and up are both NULL and so are direction and
   origin (a file that gives its orientation is shown as it says).
   Bad values: HSO_IO_ERROR_INVALID_ARGUMENT with hso-render's message. */
hso_io_status hso_io_view_camera(const uint32_t dims[3], const float spacing[3],
                                 const float direction[9], const float origin[3],
                                 const char *dataset_name, const char *view, const float up[3],
                                 double azimuth_deg, double elevation_deg, double distance,
                                 double fov_deg, int orthographic, hso_camera *out, char *error,
                                 size_t error_size);

/* ------------------------------------------------------------------------------------------ */
/* Volumes larger than memory                                                                 */
/* ------------------------------------------------------------------------------------------ */

/* What hso_io_read_volume would give, without reading the voxels: a volume whose voxels are
   NULL and size_bytes 0 (name, format, type, dims, spacing, orientation, notes), from the
   header alone (a raw file: its name and size), with the payload's size checked against the
   file. Only the formats hso_io_render_bricks reads: raw (.raw, .raw.gz), NRRD (raw or gzip
   encoding), MetaImage and NIfTI-1, with voxels stored as uint8, uint16, int16 or float32 and
   no value scaling; anything else fails with HSO_IO_ERROR_INPUT and a message saying why. Its
   dims, spacing, direction and origin are what hso_io_view_camera takes. Free with
   hso_io_volume_free(). */
hso_io_status hso_io_read_volume_info(const char *path, const hso_io_read_options *options,
                                      hso_io_volume **out, char *error, size_t error_size);

/* How hso_io_render_bricks cuts and reads the volume (hso-render --max-memory, --bricks, --cut,
   --temp-dir, --threads, --simd). Zero fields are the defaults. */
typedef struct hso_io_brick_options {
    uint64_t max_memory;      /* bytes the whole process may hold, the images aside (its code and
                                 libraries, a brick's voxels and engine block, the work grid):
                                 bricks are cut until the largest fits. 0 = no limit (then bricks
                                 must be given) */
    uint32_t bricks;          /* 0 = the fewest that fit max_memory; else exactly this many
                                 (1 .. 65536), HSO_IO_ERROR_INPUT if the largest does not fit */
    int cut_by_work;          /* 0: bricks of equal voxels (the fewest for a limit); non-zero:
                                 of equal expected samples under the transfer function and camera */
    const char *temp_dir;     /* a compressed file is decoded once into a temporary file here
                                 (removed before returning); NULL = $TMPDIR, else /tmp */
    uint32_t worker_count;    /* 0 = 2 */
    hso_simd simd;            /* 0 = HSO_SIMD_AUTO */
    void (*progress)(uint32_t done, uint32_t total, void *user);  /* NULL, or called before the
                                 first brick (done 0) and after each */
    void *user;
} hso_io_brick_options;

/* What a brick render did. */
typedef struct hso_io_brick_report {
    uint32_t brick_count;
    uint64_t samples;              /* summed over the bricks (hso_render_stats.samples) */
    uint64_t lattice_points;       /* summed: the whole volume's, shared out */
    uint64_t least_brick_samples, most_brick_samples;
    double work_balance;           /* least over most: 1 = every brick took the same work */
    uint64_t largest_brick_bytes;  /* the largest brick's voxels plus engine block */
    uint64_t peak_resident_bytes;  /* the process's peak resident size so far (getrusage) */
    uint64_t decoded_copy_bytes;   /* a compressed file's temporary copy; 0 for stored data */
    double milliseconds;           /* the whole call */
} hso_io_brick_report;

/* Renders the volume at path brick by brick, as hso-render --max-memory does: one pass over
   the file (a compressed payload decoded into a temporary stored copy) for the value range and
   the work grid, then each brick read, rendered on the global lattice, composited front to back
   in visibility order and freed before the next is read. The picture is that of the whole
   volume rendered with the same desc, up to float rounding (docs/MPI.md, "Exactness"); early
   termination happens per brick, so give render->termination_opacity 1 for the whole render's
   picture at 1. transfer_function: a preset or file (NULL = hso_io_default_transfer_function),
   fitted to the whole volume's values as hso-render fits it. render: hso_render_desc as for
   hso_render (a camera of all zeros = hso-render's default orbit camera); projections,
   pre-integration and label tables give HSO_IO_ERROR_INVALID_ARGUMENT. image: RGBA8 or RGBA32F
   (row_stride 0 = packed), written only on success (premultiplied, over render->background).
   report may be NULL. options, bricks: NULL = defaults (bricks NULL or with neither max_memory
   nor bricks set: HSO_IO_ERROR_INVALID_ARGUMENT). */
hso_io_status hso_io_render_bricks(const char *path, const hso_io_read_options *options,
                                   const char *transfer_function, const hso_render_desc *render,
                                   const hso_io_brick_options *bricks, const hso_image *image,
                                   hso_io_brick_report *report, char *error, size_t error_size);

#ifdef __cplusplus
}
#endif

#endif /* HSO_HSO_IO_H */
