/* Links the installed libhso_io next to libhso: reads the volume file given on the command line
   (run.sh writes a small NRRD ball), bakes the default preset fitted to its values, renders it
   with hso-render's orbit camera and checks the pixels. Proof that hso_io.h, libhso_io and its
   zlib/OpenImageIO dependencies fit together once installed. */
#define _POSIX_C_SOURCE 200112L /* posix_memalign: C99 has no aligned allocation */
#include <hso/hso.h>
#include <hso/hso_io.h>
#include <stdio.h>
#include <stdlib.h>

enum { W = 16, H = 16 };

int main(int argc, char **argv) {
    char error[HSO_IO_ERROR_SIZE];
    unsigned char pixels[W * H * 4];
    hso_io_volume *volume = NULL;
    hso_io_transfer_table *table = NULL;
    hso_engine_desc desc = {0};
    hso_memory_requirements req;
    hso_engine_info info;
    hso_render_desc rd = {0};
    hso_image image = {0};
    hso_engine *engine = NULL;
    void *block = NULL;
    int status;

    if (argc != 2) {
        fprintf(stderr, "usage: hso_io_consumer VOLUME\n");
        return 2;
    }
    if (hso_io_version() != HSO_VERSION || hso_io_preset_count() == 0) {
        fprintf(stderr, "io consumer: version %u or no presets\n", (unsigned)hso_io_version());
        return 1;
    }
    if (hso_io_read_volume(argv[1], NULL, &volume, error, sizeof error) != HSO_IO_OK) {
        fprintf(stderr, "io consumer: %s\n", error);
        return 1;
    }
    /* A bad file must fail with the tools' message, not crash. */
    {
        hso_io_volume *missing = NULL;
        if (hso_io_read_volume("no-such-volume.nrrd", NULL, &missing, error, sizeof error) !=
                HSO_IO_ERROR_INPUT ||
            missing != NULL || error[0] == '\0') {
            fprintf(stderr, "io consumer: a missing file was not refused\n");
            return 1;
        }
    }
    hso_io_volume_describe(volume, &desc.volume);
    if (hso_engine_memory_requirements(&desc, &req) != HSO_OK) return 1;
    if (posix_memalign(&block, req.alignment < sizeof(void *) ? sizeof(void *) : req.alignment,
                       req.size) != 0)
        return 1;
    status = hso_engine_create(&desc, block, req.size, &engine);
    if (status == HSO_OK) status = hso_engine_get_info(engine, &info);
    if (status != HSO_OK) {
        fprintf(stderr, "io consumer: %s\n", hso_status_string((hso_status)status));
        return 1;
    }
    if (hso_io_transfer_function(hso_io_default_transfer_function(volume, 0), info.value_min,
                                 info.value_max, &table, error, sizeof error) != HSO_IO_OK ||
        hso_io_orbit_camera(volume->dims, volume->spacing, volume->name, 0, 20, 1.5, 30, 0,
                            &rd.camera, error, sizeof error) != HSO_IO_OK) {
        fprintf(stderr, "io consumer: %s\n", error);
        return 1;
    }
    image.pixels = pixels;
    image.width = W;
    image.height = H;
    status = hso_engine_set_transfer_function(engine, &table->desc);
    hso_io_transfer_table_free(table); /* the engine copied it */
    if (status == HSO_OK) status = hso_render(engine, &rd, &image, NULL);
    hso_engine_destroy(engine);
    free(block);
    if (status != HSO_OK) {
        fprintf(stderr, "io consumer: %s\n", hso_status_string((hso_status)status));
        return 1;
    }
    /* The ball fills the centre of the view and misses the corner. */
    if (pixels[((H / 2) * W + W / 2) * 4 + 3] == 0 || pixels[3] != 0) {
        fprintf(stderr, "io consumer: unexpected pixels (centre alpha %d, corner alpha %d)\n",
                pixels[((H / 2) * W + W / 2) * 4 + 3], pixels[3]);
        return 1;
    }
    printf("io consumer: read %s (%s, %ux%ux%u) and rendered it\n", volume->name, volume->format,
           volume->dims[0], volume->dims[1], volume->dims[2]);
    hso_io_volume_free(volume);
    return 0;
}
