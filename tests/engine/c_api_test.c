/* The public header from plain C99 (compiled -std=c99 -pedantic -Werror): query, create in
   caller memory (at the widest SIMD level, read back from the engine info), set a transfer
   function, render a procedural sphere, check pixels; then the aliasing a C caller can get
   wrong (an image inside the engine's block, a second create over the live engine, voxels
   inside a block) and stopping a render with the cancel flag and the sample budget; destroy. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hso/hso.h"

#define N 32

static int failures = 0;
#define EXPECT(cond)                                                       \
    do {                                                                   \
        if (!(cond)) {                                                     \
            fprintf(stderr, "%s:%d: expected %s\n", __FILE__, __LINE__, #cond); \
            ++failures;                                                    \
        }                                                                  \
    } while (0)

int main(void) {
    static unsigned char voxels[N * N * N];
    static unsigned char pixels[64 * 48 * 4];
    float rgba[2 * 4] = {1, 1, 1, 0, 1, 0.5f, 0.25f, 0.5f};
    hso_engine_desc desc;
    hso_memory_requirements req;
    hso_transfer_function_desc tf;
    hso_render_desc rd;
    hso_image image;
    hso_render_stats stats;
    hso_engine_info info;
    hso_engine *engine = NULL;
    void *block;
    int x, y, z;

    for (z = 0; z < N; ++z)
        for (y = 0; y < N; ++y)
            for (x = 0; x < N; ++x) {
                const int dx = x - N / 2, dy = y - N / 2, dz = z - N / 2;
                voxels[x + N * (y + N * z)] = (unsigned char)(dx * dx + dy * dy + dz * dz < 100 ? 200 : 0);
            }

    EXPECT(hso_version() == HSO_VERSION);
    EXPECT(strcmp(hso_status_string(HSO_OK), "ok") == 0);
    EXPECT(hso_status_string((hso_status)12345) != NULL);
    EXPECT(strcmp(hso_status_string(HSO_ERROR_SIMD_UNSUPPORTED), "unknown status") != 0);
    printf("HSO_ERROR_SIMD_UNSUPPORTED: %s\n", hso_status_string(HSO_ERROR_SIMD_UNSUPPORTED));

    memset(&desc, 0, sizeof desc);
    desc.volume.voxels = voxels;
    desc.volume.type = HSO_VOXEL_UINT8;
    desc.volume.dims[0] = desc.volume.dims[1] = desc.volume.dims[2] = N;
    desc.simd = HSO_SIMD_SCALAR; /* the scalar level exists on every CPU */
    EXPECT(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    /* ORIENTATION: a sheared direction matrix is refused; an x flip about the far face is
       accepted (and the identity, all zero, is the default). */
    desc.volume.direction[0] = 1.0f;
    desc.volume.direction[1] = 0.5f;
    desc.volume.direction[4] = desc.volume.direction[8] = 1.0f;
    EXPECT(hso_engine_memory_requirements(&desc, &req) == HSO_ERROR_INVALID_ORIENTATION);
    printf("HSO_ERROR_INVALID_ORIENTATION: %s\n", hso_status_string(HSO_ERROR_INVALID_ORIENTATION));
    desc.volume.direction[0] = -1.0f;
    desc.volume.direction[1] = 0.0f;
    desc.volume.origin[0] = (float)(N - 1);
    EXPECT(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    memset(desc.volume.direction, 0, sizeof desc.volume.direction);
    memset(desc.volume.origin, 0, sizeof desc.volume.origin);
    desc.simd = HSO_SIMD_AUTO;   /* the widest level this CPU has */
    EXPECT(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    EXPECT(req.size > 0 && req.alignment == 64);

    block = malloc(req.size + req.alignment);
    {
        /* Align by hand: aligned_alloc is C11. */
        unsigned char *p = (unsigned char *)block;
        size_t misalign = (size_t)((uintptr_t)p % req.alignment);
        void *aligned = p + (misalign ? req.alignment - misalign : 0);
        EXPECT(hso_engine_create(&desc, aligned, req.size - 1, &engine) == HSO_ERROR_OUT_OF_MEMORY);
        EXPECT(engine == NULL);
        EXPECT(hso_engine_create(&desc, aligned, req.size, &engine) == HSO_OK);
    }
    EXPECT(engine != NULL);
    EXPECT(hso_engine_get_info(engine, &info) == HSO_OK);
    EXPECT(info.simd == HSO_SIMD_SCALAR || info.simd == HSO_SIMD_AVX2 || info.simd == HSO_SIMD_AVX512);
    EXPECT(info.simd_lanes == (info.simd == HSO_SIMD_AVX512 ? 16u : info.simd == HSO_SIMD_AVX2 ? 8u : 1u));
    printf("engine simd level %d, %u lanes\n", (int)info.simd, (unsigned)info.simd_lanes);

    memset(&tf, 0, sizeof tf);
    tf.rgba = rgba;
    tf.entry_count = 2;
    tf.window_lo = 100;
    tf.window_hi = 200;
    EXPECT(hso_engine_set_transfer_function(engine, &tf) == HSO_OK);

    memset(&rd, 0, sizeof rd); /* default camera, step, accelerator */
    memset(&image, 0, sizeof image);
    image.pixels = pixels;
    image.width = 64;
    image.height = 48;
    EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_OK);
    EXPECT(stats.rays == 64 * 48);
    EXPECT(stats.samples > 0);
    /* The sphere is in the middle of the default view; the corner sees only background. */
    EXPECT(pixels[(24 * 64 + 32) * 4 + 3] > 200);
    EXPECT(pixels[3] == 0);

    image.width = 0;
    EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_INVALID_IMAGE);
    EXPECT(stats.rays == 0);

    /* Aliasing: each is refused and writes nothing. */
    image.width = 64;
    {
        hso_engine *second = engine;
        unsigned char *inside = (unsigned char *)engine + 64;
        unsigned char saved[16 * 4];
        memcpy(saved, inside, 16 * 4);
        image.pixels = inside;
        image.width = 4;
        image.height = 4;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_OVERLAP);
        EXPECT(memcmp(saved, inside, 16 * 4) == 0);
        EXPECT(hso_engine_create(&desc, engine, req.size, &second) == HSO_ERROR_BLOCK_IN_USE);
        EXPECT(second == NULL);
        image.pixels = voxels + 100;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_OVERLAP);
        image.pixels = pixels;
        image.width = 64;
        image.height = 48;
    }
    /* Stopping: a set flag cancels before any ray, a budget of one sample is exceeded; either
       way every pixel is the background (0 here). */
    {
        uint32_t cancel = 1;
        int i, background = 1;
        rd.cancel = &cancel;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_CANCELLED);
        for (i = 0; i < 64 * 48 * 4; ++i) background = background && pixels[i] == 0;
        EXPECT(background);
        cancel = 0;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_OK);
        EXPECT(pixels[(24 * 64 + 32) * 4 + 3] > 200);
        rd.max_samples = 1;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_WORK_LIMIT);
        EXPECT(pixels[(24 * 64 + 32) * 4 + 3] == 0);
        EXPECT(stats.samples == 0);
        printf("HSO_ERROR_WORK_LIMIT: %s\n", hso_status_string(HSO_ERROR_WORK_LIMIT));
    }
    /* A MIP with a clip plane that keeps world x >= 16 and a crop box of the whole volume. The
       default camera looks along +z, so world +x is the image's left: left of the centre the
       sphere shows at the table's opacity for 200 (0.5, so 128), right of it nothing. */
    {
        memset(&rd, 0, sizeof rd);
        rd.mode = HSO_MODE_MIP;
        rd.clip_plane_count = 1;
        rd.clip_planes[0][0] = 1.0f;
        rd.clip_planes[0][3] = -16.0f;
        rd.crop = 1;
        rd.crop_box[1] = rd.crop_box[3] = rd.crop_box[5] = N - 1;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_OK);
        EXPECT(pixels[(24 * 64 + 26) * 4 + 3] == 128);
        EXPECT(pixels[(24 * 64 + 38) * 4 + 3] == 0);
        rd.crop_box[1] = N; /* past the volume */
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_INVALID_ARGUMENT);
    }

    /* A label table: the sphere's voxels hold 200, entry 200 is red at opacity 0.5, every other
       entry transparent. Nearest-label classification: red, never a blend; a projection of
       labels is refused, and so is a labels value other than 0 or 1. */
    {
        static float label_rgba[201 * 4];
        label_rgba[200 * 4 + 0] = 1.0f;
        label_rgba[200 * 4 + 3] = 0.5f;
        memset(&tf, 0, sizeof tf);
        tf.rgba = label_rgba;
        tf.entry_count = 201;
        tf.labels = 2;
        EXPECT(hso_engine_set_transfer_function(engine, &tf) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
        tf.labels = 1; /* the window (0, 0 here) is ignored */
        EXPECT(hso_engine_set_transfer_function(engine, &tf) == HSO_OK);
        memset(&rd, 0, sizeof rd);
        rd.shading = HSO_SHADING_PHONG;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_OK);
        EXPECT(pixels[(24 * 64 + 32) * 4 + 0] > 200);
        EXPECT(pixels[(24 * 64 + 32) * 4 + 3] > 200);
        EXPECT(pixels[3] == 0);
        rd.mode = HSO_MODE_MIP;
        rd.shading = HSO_SHADING_DEFAULT;
        EXPECT(hso_render(engine, &rd, &image, &stats) == HSO_ERROR_INVALID_ARGUMENT);
    }

    hso_engine_destroy(engine);
    /* The voxels inside an engine block: refused, the voxels untouched. */
    {
        unsigned char *p = (unsigned char *)block;
        size_t misalign = (size_t)((uintptr_t)p % req.alignment);
        unsigned char *aligned = p + (misalign ? req.alignment - misalign : 0);
        memset(aligned, 7, 64);
        desc.volume.voxels = aligned;
        desc.volume.dims[0] = desc.volume.dims[1] = desc.volume.dims[2] = 4;
        EXPECT(hso_engine_create(&desc, aligned, req.size, &engine) == HSO_ERROR_OVERLAP);
        EXPECT(engine == NULL);
        EXPECT(aligned[0] == 7 && aligned[63] == 7);
    }
    free(block);
    if (failures) fprintf(stderr, "%d failure(s)\n", failures);
    return failures ? 1 : 0;
}
