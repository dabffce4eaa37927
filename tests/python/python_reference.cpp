// The C side of the Python binding test: renders one fixed scene through libhso (linked
// statically, the C path) and writes what Python must reproduce bit for bit, plus the sizes of
// the public structs so the ctypes mirror can be checked against the compiler's layout.
//   python_reference OUT_DIR  ->  volume.bin, tf.bin, rgba32f.bin, rgba8.bin,
//                                 rgba32f_preintegrated.bin, rgba32f_mip_clipped.bin,
//                                 struct_sizes.txt
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hso/hso.h"
#include "scene.h"

namespace {

bool write(const std::string &path, const void *data, size_t bytes) {
    std::FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = std::fwrite(data, 1, bytes, f) == bytes;
    return std::fclose(f) == 0 && ok;
}

int fail(const char *what, hso_status s) {
    std::fprintf(stderr, "python_reference: %s: %s\n", what, hso_status_string(s));
    return 1;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: python_reference OUT_DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    const std::vector<uint16_t> voxels = reference_scene::volume();
    const std::vector<float> tf = reference_scene::transfer_function();

    hso_engine_desc desc = reference_scene::engine_desc(voxels.data());
    desc.preintegration = 1;  // for the third image; the plain renders do not depend on it
    hso_memory_requirements req;
    hso_status s = hso_engine_memory_requirements(&desc, &req);
    if (s != HSO_OK) return fail("memory requirements", s);
    void *block = std::aligned_alloc(req.alignment, (req.size + req.alignment - 1) / req.alignment * req.alignment);
    hso_engine *engine = nullptr;
    s = hso_engine_create(&desc, block, req.size, &engine);
    if (s != HSO_OK) return fail("create", s);
    hso_transfer_function_desc tfd = reference_scene::tf_desc(tf.data());
    s = hso_engine_set_transfer_function(engine, &tfd);
    if (s != HSO_OK) return fail("transfer function", s);

    hso_render_desc rd = reference_scene::render_desc();
    std::vector<float> f32(size_t(reference_scene::kWidth) * reference_scene::kHeight * 4), pre(f32.size()),
        mip(f32.size());
    std::vector<uint8_t> u8(f32.size());
    hso_image image{};
    image.width = reference_scene::kWidth;
    image.height = reference_scene::kHeight;
    image.pixels = f32.data();
    image.format = HSO_FORMAT_RGBA32F;
    s = hso_render(engine, &rd, &image, nullptr);
    if (s == HSO_OK) {
        image.pixels = u8.data();
        image.format = HSO_FORMAT_RGBA8;
        s = hso_render(engine, &rd, &image, nullptr);
    }
    if (s == HSO_OK) {
        rd.preintegrate = 1;
        image.pixels = pre.data();
        image.format = HSO_FORMAT_RGBA32F;
        s = hso_render(engine, &rd, &image, nullptr);
    }
    if (s == HSO_OK) {  // the fourth: MIP, clipped (test_binding.py spells out the same settings)
        rd.preintegrate = 0;
        rd.mode = HSO_MODE_MIP;
        rd.shading = HSO_SHADING_NONE;  // a projection takes no shading
        rd.clip_plane_count = 1;
        const float plane[4] = {1.0f, 0.5f, 0.0f, -9.0f};
        for (int c = 0; c < 4; ++c) rd.clip_planes[0][c] = plane[c];
        rd.crop = 1;
        const uint32_t box[6] = {0, 20, 2, 18, 1, 15};
        for (int c = 0; c < 6; ++c) rd.crop_box[c] = box[c];
        image.pixels = mip.data();
        s = hso_render(engine, &rd, &image, nullptr);
    }
    hso_engine_destroy(engine);
    std::free(block);
    if (s != HSO_OK) return fail("render", s);

    char sizes[1024];
    std::snprintf(sizes, sizeof sizes,
                  "hso_volume_desc %zu\nhso_engine_desc %zu\nhso_memory_requirements %zu\n"
                  "hso_transfer_function_desc %zu\nhso_camera %zu\nhso_render_desc %zu\nhso_image %zu\n"
                  "hso_render_stats %zu\nhso_engine_info %zu\n",
                  sizeof(hso_volume_desc), sizeof(hso_engine_desc), sizeof(hso_memory_requirements),
                  sizeof(hso_transfer_function_desc), sizeof(hso_camera), sizeof(hso_render_desc),
                  sizeof(hso_image), sizeof(hso_render_stats), sizeof(hso_engine_info));
    const bool ok = write(dir + "/volume.bin", voxels.data(), voxels.size() * 2) &&
                    write(dir + "/tf.bin", tf.data(), tf.size() * 4) &&
                    write(dir + "/rgba32f.bin", f32.data(), f32.size() * 4) &&
                    write(dir + "/rgba8.bin", u8.data(), u8.size()) &&
                    write(dir + "/rgba32f_preintegrated.bin", pre.data(), pre.size() * 4) &&
                    write(dir + "/rgba32f_mip_clipped.bin", mip.data(), mip.size() * 4) &&
                    write(dir + "/struct_sizes.txt", sizes, std::string(sizes).size());
    if (!ok) {
        std::fprintf(stderr, "python_reference: cannot write to %s\n", dir.c_str());
        return 1;
    }
    return 0;
}
