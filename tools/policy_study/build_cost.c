// The octree builds' cost on warm memory: creates an engine on a uint8 volume, then destroys and
// re-creates it 15 times in the same block (touched once beforehand, so no build pays first-touch
// page faults) and prints the medians of hso_engine_info's C and H build times. Build it against
// a build's libhso.a (docs/DESIGN.md, "The octrees", Build cost):
//   gcc -O2 -Iengine/include tools/policy_study/build_cost.c build/engine/libhso.a -lstdc++ -lpthread -lm -o /tmp/build_cost
//   chrt -f 50 /tmp/build_cost ../shared/data/engine_256x256x128_uint8.raw.gz 256 256 128 2
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include "hso/hso.h"
int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return x < y ? -1 : x > y; }
int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s VOLUME.raw.gz X Y Z WORKERS (uint8)\n", argv[0]);
        return 2;
    }
    const unsigned nx = atoi(argv[2]), ny = atoi(argv[3]), nz = atoi(argv[4]), workers = atoi(argv[5]);
    const size_t n = (size_t)nx * ny * nz;
    unsigned char *voxels = malloc(n);
    char cmd[1024]; snprintf(cmd, sizeof cmd, "zcat '%s'", argv[1]);
    FILE *f = popen(cmd, "r");
    if (!voxels || !f || fread(voxels, 1, n, f) != n) {
        fprintf(stderr, "cannot read %zu voxels from %s\n", n, argv[1]);
        return 1;
    }
    pclose(f);
    hso_engine_desc d = {0};
    d.volume.voxels = voxels; d.volume.type = HSO_VOXEL_UINT8;
    d.volume.dims[0] = nx; d.volume.dims[1] = ny; d.volume.dims[2] = nz;
    for (int a = 0; a < 3; ++a) d.volume.spacing[a] = 1.0f;
    d.worker_count = workers;
    hso_memory_requirements req;
    if (hso_engine_memory_requirements(&d, &req) != HSO_OK) return 1;
    void *block = aligned_alloc(64, (req.size + 63) / 64 * 64);
    if (!block) return 1;
    memset(block, 0, req.size);  // every page touched before the first build
    double c[15], h[15];
    for (int r = 0; r < 15; ++r) {
        hso_engine *e = NULL;
        if (hso_engine_create(&d, block, req.size, &e) != HSO_OK) return 1;
        hso_engine_info info; hso_engine_get_info(e, &info);
        c[r] = info.octree_build_ns / 1e6; h[r] = info.half_skewed_build_ns / 1e6;
        hso_engine_destroy(e);
    }
    qsort(c, 15, sizeof(double), cmp); qsort(h, 15, sizeof(double), cmp);
    printf("workers %u: C build median %.3f ms (min %.3f), H build %.3f ms\n", workers, c[7], c[0], h[7]);
    free(block);
    free(voxels);
    return 0;
}
