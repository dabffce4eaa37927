// Times transfer-function changes of a uint8 volume through the public API, with and without
// pre-integration: 21 changes alternating two ramps, the median of the last 20 (the first also
// touches the block's pages). docs/DESIGN.md quotes it ("Pre-integration's own bytes"):
//   gcc -O2 -Iengine/include tools/policy_study/tf_change_cost.c build/engine/libhso.a -lstdc++ -lpthread -lm -o /tmp/tf_change_cost
//   /tmp/tf_change_cost ../shared/data/engine_256x256x128_uint8.raw.gz 256 256 128
#include <hso/hso.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int by_value(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s VOLUME.raw.gz X Y Z (uint8)\n", argv[0]);
        return 2;
    }
    const unsigned nx = (unsigned)atoi(argv[2]), ny = (unsigned)atoi(argv[3]), nz = (unsigned)atoi(argv[4]);
    const size_t n = (size_t)nx * ny * nz;
    unsigned char *voxels = malloc(n);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "zcat '%s'", argv[1]);
    FILE *f = popen(cmd, "r");
    if (!voxels || !f || fread(voxels, 1, n, f) != n) {
        fprintf(stderr, "cannot read %zu voxels from %s\n", n, argv[1]);
        return 1;
    }
    pclose(f);
    float ramps[2][256 * 4];
    for (int i = 0; i < 256; ++i)
        for (int k = 0; k < 2; ++k) {
            ramps[k][4 * i] = ramps[k][4 * i + 1] = ramps[k][4 * i + 2] = 1.0f;
            ramps[k][4 * i + 3] = i > (k ? 100 : 120) ? 0.05f : 0.0f;
        }
    for (uint32_t pre = 0; pre < 2; ++pre) {
        hso_engine_desc d = {0};
        d.volume.voxels = voxels;
        d.volume.type = HSO_VOXEL_UINT8;
        d.volume.dims[0] = nx;
        d.volume.dims[1] = ny;
        d.volume.dims[2] = nz;
        for (int a = 0; a < 3; ++a) d.volume.spacing[a] = 1.0f;
        d.worker_count = 2;
        d.preintegration = pre;
        hso_memory_requirements req;
        hso_engine *e = NULL;
        void *block = NULL;
        if (hso_engine_memory_requirements(&d, &req) != HSO_OK ||
            !(block = aligned_alloc(64, (req.size + 63) / 64 * 64)) ||
            hso_engine_create(&d, block, req.size, &e) != HSO_OK) {
            fprintf(stderr, "cannot create the engine\n");
            return 1;
        }
        double ms[21];
        for (int r = 0; r < 21; ++r) {
            const hso_transfer_function_desc tf = {ramps[r & 1], 256, 0.0f, 255.0f, 0};
            const double t0 = now_ms();
            if (hso_engine_set_transfer_function(e, &tf) != HSO_OK) return 1;
            ms[r] = now_ms() - t0;
        }
        qsort(ms + 1, 20, sizeof(double), by_value);
        printf("%s preintegration %u: tf change median %.3f ms (first %.3f), transfer_function_bytes %zu\n", argv[1],
               pre, (ms[10] + ms[11]) / 2, ms[0], req.transfer_function_bytes);
        hso_engine_destroy(e);
        free(block);
    }
    free(voxels);
    return 0;
}
