/* Links the installed libhso, renders a 16^3 ball into an 8x8 image and checks the result:
   proof that the installed header, library and package files fit together. */
#define _POSIX_C_SOURCE 200112L /* posix_memalign: C99 has no aligned allocation */
#include <hso/hso.h>
#include <stdio.h>
#include <stdlib.h>

int main(void) {
    static unsigned char voxels[16 * 16 * 16];
    unsigned char pixels[8 * 8 * 4];
    float rgba[8] = {1, 1, 1, 0, 1, 1, 1, 1};
    hso_engine_desc desc = {0};
    hso_memory_requirements req;
    hso_transfer_function_desc tf = {0};
    hso_render_desc rd = {0};
    hso_image image = {0};
    hso_engine *engine = NULL;
    void *block = NULL;
    int x, y, z, status;

    if (hso_version() != HSO_VERSION) {
        fprintf(stderr, "consumer: header version %d, library version %u\n", HSO_VERSION, (unsigned)hso_version());
        return 1;
    }
    for (z = 0; z < 16; ++z)
        for (y = 0; y < 16; ++y)
            for (x = 0; x < 16; ++x) {
                const int dx = x - 8, dy = y - 8, dz = z - 8;
                voxels[x + 16 * (y + 16 * z)] = (unsigned char)(dx * dx + dy * dy + dz * dz < 25 ? 255 : 0);
            }
    desc.volume.voxels = voxels;
    desc.volume.dims[0] = desc.volume.dims[1] = desc.volume.dims[2] = 16;
    if (hso_engine_memory_requirements(&desc, &req) != HSO_OK) return 1;
    if (posix_memalign(&block, req.alignment < sizeof(void *) ? sizeof(void *) : req.alignment, req.size) != 0)
        return 1;
    status = hso_engine_create(&desc, block, req.size, &engine);
    if (status != HSO_OK) {
        fprintf(stderr, "consumer: %s\n", hso_status_string((hso_status)status));
        return 1;
    }
    tf.rgba = rgba;
    tf.entry_count = 2;
    tf.window_lo = 0;
    tf.window_hi = 255;
    image.pixels = pixels;
    image.width = image.height = 8;
    status = hso_engine_set_transfer_function(engine, &tf);
    if (status == HSO_OK) status = hso_render(engine, &rd, &image, NULL);
    hso_engine_destroy(engine);
    free(block);
    if (status != HSO_OK) {
        fprintf(stderr, "consumer: %s\n", hso_status_string((hso_status)status));
        return 1;
    }
    /* The ball fills the centre of the view and misses the corner. */
    if (pixels[(4 * 8 + 4) * 4 + 3] < 200 || pixels[3] != 0) {
        fprintf(stderr, "consumer: unexpected pixels (centre alpha %d, corner alpha %d)\n",
                pixels[(4 * 8 + 4) * 4 + 3], pixels[3]);
        return 1;
    }
    printf("consumer: hso %d.%d.%d rendered the ball\n", HSO_VERSION_MAJOR, HSO_VERSION_MINOR, HSO_VERSION_PATCH);
    return 0;
}
