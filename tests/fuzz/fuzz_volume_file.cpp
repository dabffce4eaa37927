// libFuzzer target: the volume-file readers, through load_volume() (so every format it
// dispatches to, present and future, is fuzzed: raw named NAME_XxYxZ_TYPE.raw[.gz], NRRD,
// MetaImage, NIfTI-1, and whatever is sniffed from content).
//
// Input: FILE NAME '\n' FLAGS [OVERRIDES] CONTENT
//   FILE NAME  up to 48 bytes of [A-Za-z0-9._%-] (anything else becomes '_'); it picks the
//              reader by extension or naming convention, as on the command line
//   FLAGS      bit 0: --dims (3 bytes, each 1 + b % 16), bit 1: --type (1 byte), bit 2: --spacing
//              (3 bytes, each (b + 1) / 16)
//   CONTENT    the file's bytes, written to a private temporary directory
//
// A reader may refuse the file (hso_tools::ToolError); anything else is a finding: a crash, a
// sanitizer report, another exception (std::bad_alloc from a size a header invented,
// std::out_of_range from a number parser), an allocation above libFuzzer's malloc limit, a
// hang. A volume it accepts must also be one the engine accepts: dims 1..65535, storage
// holding every voxel, finite positive spacings, and (small ones) an engine and a render.
// Each file is also read as a box (read_volume_info, load_volume_box, volume_file.h): a box
// read may refuse, but what it accepts must be load_volume's voxels and type at those indices.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/zlib/volume_file.h"
#include "hso/hso.h"

namespace {

std::string g_dir;

[[noreturn]] void finding(const std::string &what) {
    std::fprintf(stderr, "fuzz_volume_file: %s\n", what.c_str());
    std::abort();
}

void check_volume(const hso_tools::VolumeFile &v) {
    for (int a = 0; a < 3; ++a) {
        if (v.dims[a] < 1 || v.dims[a] > HSO_MAX_DIM) finding("accepted dims outside 1..65535");
        if (!std::isfinite(v.spacing[a]) || !(v.spacing[a] > 0.0f)) finding("accepted a spacing that is not finite and > 0");
    }
    if (v.type != HSO_VOXEL_UINT8 && v.type != HSO_VOXEL_UINT16 && v.type != HSO_VOXEL_INT16 &&
        v.type != HSO_VOXEL_FLOAT32)
        finding("accepted an unknown voxel type");
    if (uint64_t(v.storage.size()) * 2 < v.voxel_count() * v.voxel_bytes()) finding("storage shorter than the voxels");
    hso_engine_desc d{};
    d.volume.voxels = v.voxels();
    d.volume.type = v.type;
    std::memcpy(d.volume.dims, v.dims, sizeof d.volume.dims);
    std::memcpy(d.volume.spacing, v.spacing, sizeof d.volume.spacing);
    d.worker_count = 1;
    hso_memory_requirements req;
    const hso_status s = hso_engine_memory_requirements(&d, &req);
    // The one refusal a reader may leave to the engine: spacings more than 1000x apart.
    if (s == HSO_ERROR_INVALID_SPACING) return;
    if (s != HSO_OK) finding(std::string("the engine refuses an accepted volume: ") + hso_status_string(s));
    if (v.voxel_count() > 4096) return;
    void *block = std::aligned_alloc(req.alignment, (req.size + req.alignment - 1) & ~(req.alignment - 1));
    hso_engine *e = nullptr;
    if (hso_engine_create(&d, block, req.size, &e) != HSO_OK) finding("engine creation failed");
    const float rgba[8] = {0, 0, 0, 0, 1, 1, 1, 0.5f};
    hso_transfer_function_desc tf{rgba, 2, -32768.0f, 65535.0f, 0};
    if (hso_engine_set_transfer_function(e, &tf) != HSO_OK) finding("transfer function refused");
    float px[4 * 4 * 4];
    hso_image im{px, 4, 4, 0, HSO_FORMAT_RGBA32F};
    hso_render_desc rd{};
    if (hso_render(e, &rd, &im, nullptr) != HSO_OK) finding("default render failed");
    for (float p : px)
        if (!std::isfinite(p)) finding("non-finite pixel");
    hso_engine_destroy(e);
    std::free(block);
}

// The middle third of the volume (at least one voxel per axis), read as a box.
void check_box(const std::string &path, const hso_tools::VolumeOverrides &o, const hso_tools::VolumeFile *whole) {
    try {
        const hso_tools::VolumeFile info = hso_tools::read_volume_info(path, o);
        hso_tools::VoxelBox b;
        for (int a = 0; a < 3; ++a) {
            b.first[a] = info.dims[a] / 3;
            b.end[a] = info.dims[a] - info.dims[a] / 3;
        }
        const hso_tools::VolumeFile part = hso_tools::load_volume_box(path, o, b);
        if (!whole) return;  // the whole read refused damage past the box: allowed (volume_file.h)
        if (part.type != whole->type || info.type != whole->type) finding("a box read's type differs from load_volume's");
        if (part.notes != whole->notes && b.end[2] == whole->dims[2] && b.end[1] == whole->dims[1] &&
            b.end[0] == whole->dims[0])
            finding("the box holding the last voxel has other notes than load_volume");
        const size_t n = whole->voxel_bytes();
        const unsigned char *w = static_cast<const unsigned char *>(whole->voxels());
        const unsigned char *p = static_cast<const unsigned char *>(part.voxels());
        for (uint32_t z = b.first[2], i = 0; z < b.end[2]; ++z)
            for (uint32_t y = b.first[1]; y < b.end[1]; ++y)
                for (uint32_t x = b.first[0]; x < b.end[0]; ++x, ++i)
                    if (std::memcmp(w + ((uint64_t(z) * whole->dims[1] + y) * whole->dims[0] + x) * n, p + uint64_t(i) * n, n))
                        finding("a box read's voxel differs from load_volume's");
    } catch (const hso_tools::ToolError &) {
        // refused: an unsupported format or type, or the damage the whole read found
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    char pattern[] = "/tmp/hso-fuzz-volume-XXXXXX";
    if (!mkdtemp(pattern)) {
        std::perror("mkdtemp");
        std::abort();
    }
    g_dir = pattern;
    std::atexit([] { rmdir(g_dir.c_str()); });  // each input's file is removed after its run
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    size_t at = 0;
    std::string name;
    while (at < size && data[at] != '\n' && name.size() < 48) {
        const char c = char(data[at++]);
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                        c == '_' || c == '-' || c == '%';
        name += ok ? c : '_';
    }
    if (at < size && data[at] == '\n') ++at;
    if (name.empty() || name[0] == '.') name = "v" + name;
    hso_tools::VolumeOverrides o;
    const uint8_t flags = at < size ? data[at++] : 0;
    if ((flags & 1) && at + 3 <= size) {
        o.has_dims = true;
        for (int a = 0; a < 3; ++a) o.dims[a] = 1 + data[at++] % 16;
    }
    if ((flags & 2) && at < size) {
        o.has_type = true;
        const hso_voxel_type types[4] = {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32};
        o.type = types[data[at++] % 4];
    }
    if ((flags & 4) && at + 3 <= size) {
        o.has_spacing = true;
        for (int a = 0; a < 3; ++a) o.spacing[a] = float(data[at++] + 1) / 16.0f;
    }
    const std::string path = g_dir + "/" + name;
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    if (size > at) std::fwrite(data + at, 1, size - at, f);
    std::fclose(f);
    try {
        const hso_tools::VolumeFile v = hso_tools::load_volume(path, o);
        check_volume(v);
        check_box(path, o, &v);
    } catch (const hso_tools::ToolError &) {
        // a clear refusal: what bad input should get
        check_box(path, o, nullptr);
    }
    std::remove(path.c_str());
    return 0;
}
