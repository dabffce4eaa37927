// hso-policy-study: the instructions hso_render executes for every accelerator x leap mode x
// resume policy, per dataset, transfer function (translucent / opaque preset) and projection,
// at one SIMD level (default scalar; valgrind runs AVX2 but not AVX-512).
// Run under `valgrind --tool=callgrind --collect-atstart=no` (see run.sh): the client requests
// below measure each render alone, deterministically, whatever else the machine is doing. This
// is how the defaults in docs/DESIGN.md were chosen; wall-clock times live in hso-bench.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "common/core/engine_session.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/zlib/volume_file.h"

using namespace hso_tools;

namespace {

struct Config {
    hso_accelerator accel;
    hso_leap leap;
    hso_resume resume;
    std::string name;
};

std::vector<Config> configs() {
    std::vector<Config> c = {{HSO_ACCEL_NONE, HSO_LEAP_EXACT, HSO_RESUME_TOP, "none"},
                             {HSO_ACCEL_DISTANCE_MAP, HSO_LEAP_EXACT, HSO_RESUME_TOP, "dm"}};
    const char *accel[] = {"", "", "oct", "hs"}, *leap[] = {"", "tmpl", "exact"},
               *resume[] = {"", "top", "stay", "up1", "climb", "highest"};
    for (hso_accelerator a : {HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED})
        for (hso_leap l : {HSO_LEAP_TEMPLATE, HSO_LEAP_EXACT})
            for (hso_resume r : {HSO_RESUME_TOP, HSO_RESUME_STAY, HSO_RESUME_UP_ONE, HSO_RESUME_CLIMB})
                c.push_back({a, l, r, std::string(accel[a]) + "/" + leap[l] + "/" + resume[r]});
    // The largest transparent octant in one read: the conventional octree's exact leaps only.
    c.push_back({HSO_ACCEL_OCTREE, HSO_LEAP_EXACT, HSO_RESUME_HIGHEST, "oct/exact/highest"});
    return c;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: hso-policy-study VOLUME [SIZE [LEVELS [CONFIG [SIMD]]]]  (run it through tools/policy_study/run.sh)\n");
        return 2;
    }
    try {
        const uint32_t size = argc > 2 ? uint32_t(std::stoul(argv[2])) : 128;
        const uint32_t levels = argc > 3 ? uint32_t(std::stoul(argv[3])) : 0;  // 0: the default
        const std::string only = argc > 4 ? argv[4] : "";                       // one config, or all
        const hso_simd simd = argc > 5 ? parse_simd("SIMD", argv[5]) : HSO_SIMD_SCALAR;
        const VolumeFile v = load_volume(argv[1], VolumeOverrides{});
        const DatasetInfo *known = find_dataset(v.name);
        EngineSession engine(v, 1, levels, true, simd);
        std::vector<float> pixels(size_t(size) * size * 4);
        hso_image image{pixels.data(), size, size, 0, HSO_FORMAT_RGBA32F};
        for (int opaque = 0; opaque < 2; ++opaque) {
            const char *preset = known ? (opaque ? known->opaque : known->translucent) : "ramp";
            const TransferTable table = bake_transfer_function(load_transfer_function(preset));
            const hso_transfer_function_desc tf = table.desc();
            check(hso_engine_set_transfer_function(engine.get(), &tf), "transfer function");
            for (int ortho = 0; ortho < 2; ++ortho)
                for (const Config &c : configs()) {
                    if (!only.empty() && c.name != only && c.name != "none") continue;
                    hso_render_desc rd{};
                    rd.camera = orbit_camera(v, 30, 20, 1.5, 30, ortho == 1, known ? known->up_sign : 1.0f);
                    rd.accelerator = c.accel;
                    rd.leap = c.leap;
                    rd.resume = c.resume;
                    hso_render_stats st;
                    CALLGRIND_ZERO_STATS;
                    CALLGRIND_TOGGLE_COLLECT;
                    check(hso_render(engine.get(), &rd, &image, &st), "render");
                    CALLGRIND_TOGGLE_COLLECT;
                    char label[256];
                    std::snprintf(label, sizeof label, "%s|%s|%s|%s|%.2f|%.2f|%.2f", v.name.c_str(),
                                  opaque ? "opaque" : "translucent", ortho ? "ortho" : "persp", c.name.c_str(),
                                  double(st.samples) / double(st.rays), double(st.node_visits) / double(st.rays),
                                  double(st.level_shifts_down + st.level_shifts_up) / double(st.rays));
                    CALLGRIND_DUMP_STATS_AT(label);
                }
        }
    } catch (const ToolError &e) {
        std::fprintf(stderr, "hso-policy-study: %s\n", e.what());
        return e.exit_code;
    }
    return 0;
}
