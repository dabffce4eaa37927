/* The C side of tests/python/test_io.py: reads a volume through libhso_io, bakes a transfer
   function fitted to the engine's value range, builds hso-render's orbit camera and renders with
   hso-render's defaults, exactly as the Python test does through hso.io and hso.Engine. (The
   io_library test shows this path gives hso-render's very PNG.) Also writes the sizes of
   hso_io.h's structs for the ctypes mirror. C99, so it checks the header compiles as C too.
   usage: io_reference OUT_DIR VOLUME PRESET AZIMUTH ELEVATION DISTANCE FOV ORTHO WIDTH HEIGHT
   writes OUT_DIR/rgba8.bin and OUT_DIR/struct_sizes.txt */
#define _POSIX_C_SOURCE 200112L /* posix_memalign */
#include <hso/hso.h>
#include <hso/hso_io.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what, const char *message) {
    fprintf(stderr, "io_reference: %s: %s\n", what, message);
    return 1;
}

static int write_file(const char *dir, const char *name, const void *bytes, size_t size) {
    char path[4096];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f || fwrite(bytes, 1, size, f) != size || fclose(f) != 0)
        return fail("cannot write", path);
    return 0;
}

int main(int argc, char **argv) {
    char error[HSO_IO_ERROR_SIZE], sizes[512];
    hso_io_volume *volume = NULL;
    hso_io_transfer_table *table = NULL;
    hso_engine_desc desc = {0};
    hso_memory_requirements req;
    hso_engine_info info;
    hso_render_desc rd = {0};
    hso_image image = {0};
    hso_engine *engine = NULL;
    void *block = NULL;
    unsigned char *pixels;
    unsigned width, height;
    int status, n;

    if (argc != 11) {
        fprintf(stderr,
                "usage: io_reference OUT_DIR VOLUME PRESET AZIMUTH ELEVATION DISTANCE FOV ORTHO "
                "WIDTH HEIGHT\n");
        return 2;
    }
    n = snprintf(sizes, sizeof sizes,
                 "hso_io_read_options %u\nhso_io_volume %u\nhso_io_transfer_table %u\n"
                 "hso_io_transfer_request %u\nhso_transfer_function_desc %u\nhso_camera %u\n"
                 "hso_io_brick_options %u\nhso_io_brick_report %u\n",
                 (unsigned)sizeof(hso_io_read_options), (unsigned)sizeof(hso_io_volume),
                 (unsigned)sizeof(hso_io_transfer_table), (unsigned)sizeof(hso_io_transfer_request),
                 (unsigned)sizeof(hso_transfer_function_desc), (unsigned)sizeof(hso_camera),
                 (unsigned)sizeof(hso_io_brick_options), (unsigned)sizeof(hso_io_brick_report));
    if (write_file(argv[1], "struct_sizes.txt", sizes, (size_t)n)) return 1;

    if (hso_io_read_volume(argv[2], NULL, &volume, error, sizeof error) != HSO_IO_OK)
        return fail(argv[2], error);
    hso_io_volume_describe(volume, &desc.volume);
    desc.worker_count = 2;
    if (hso_engine_memory_requirements(&desc, &req) != HSO_OK)
        return fail("engine", "memory query");
    if (posix_memalign(&block, req.alignment < sizeof(void *) ? sizeof(void *) : req.alignment,
                       req.size) != 0)
        return fail("engine", "out of memory");
    status = hso_engine_create(&desc, block, req.size, &engine);
    if (status == HSO_OK) status = hso_engine_get_info(engine, &info);
    if (status != HSO_OK) return fail("engine", hso_status_string((hso_status)status));
    if (hso_io_transfer_function(argv[3], info.value_min, info.value_max, &table, error,
                                 sizeof error) != HSO_IO_OK)
        return fail(argv[3], error);
    if (hso_io_orbit_camera(volume->dims, volume->spacing, volume->name, atof(argv[4]),
                            atof(argv[5]), atof(argv[6]), atof(argv[7]), atoi(argv[8]), &rd.camera,
                            error, sizeof error) != HSO_IO_OK)
        return fail("camera", error);
    /* hso-render's defaults (tools/hso_render.cpp). */
    rd.step = 0.5f;
    rd.termination_opacity = 0.99f;
    rd.background[3] = 1.0f;
    rd.shading = HSO_SHADING_NONE;
    rd.accelerator = HSO_ACCEL_OCTREE;
    rd.leap = HSO_LEAP_EXACT;
    rd.jitter = 1;
    rd.max_samples = 100000000000ull;
    width = (unsigned)atoi(argv[9]);
    height = (unsigned)atoi(argv[10]);
    pixels = calloc((size_t)width * height, 4);
    if (!pixels) return fail("image", "out of memory");
    image.pixels = pixels;
    image.width = width;
    image.height = height;
    image.format = HSO_FORMAT_RGBA8;
    status = hso_engine_set_transfer_function(engine, &table->desc);
    if (status == HSO_OK) status = hso_render(engine, &rd, &image, NULL);
    if (status != HSO_OK) return fail("render", hso_status_string((hso_status)status));
    if (write_file(argv[1], "rgba8.bin", pixels, (size_t)width * height * 4)) return 1;
    hso_engine_destroy(engine);
    free(block);
    free(pixels);
    hso_io_transfer_table_free(table);
    hso_io_volume_free(volume);
    return 0;
}
