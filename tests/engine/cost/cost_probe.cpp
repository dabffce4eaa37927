// hso-cost-probe: renders one small fixed scene of a shared dataset and prints its counters, with
// callgrind's client requests around each hso_render call alone, so that
//
//     valgrind --tool=callgrind --collect-atstart=no hso-cost-probe VOLUME SIMD ACCEL SIZE
//
// counts exactly the instructions of the renders (deterministic for a given binary: the speed
// test, tests/engine/cost/instruction_budget.py, bounds them). Without valgrind it just renders.
// usage: hso-cost-probe VOLUME scalar|avx2|avx512 none|octree|half-skewed|distance-map SIZE
//            [shade|opaque|preintegrate|opaque-preintegrate]
// (shade: the translucent preset, shaded; opaque: the dataset's opaque preset, shaded, as
// hso-render --opaque --shade renders it; preintegrate: the translucent preset pre-integrated;
// opaque-preintegrate: the opaque preset shaded and pre-integrated, as hso-render --opaque
// --shade --preintegrate)
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "common/core/engine_session.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/zlib/volume_file.h"

using namespace hso_tools;

int main(int argc, char **argv) {
    if (argc < 5) {
        std::fprintf(stderr, "usage: hso-cost-probe VOLUME SIMD ACCEL SIZE [shade|opaque|preintegrate|opaque-preintegrate]\n");
        return 2;
    }
    try {
        const VolumeFile v = load_volume(argv[1], VolumeOverrides{});
        const hso_simd simd = parse_simd("SIMD", argv[2]);
        const std::string accel = argv[3];
        const uint32_t size = uint32_t(std::stoul(argv[4]));
        const std::string mode = argc > 5 ? argv[5] : "";
        if (!mode.empty() && mode != "shade" && mode != "opaque" && mode != "preintegrate" && mode != "opaque-preintegrate")
            throw UsageError("MODE: '" + mode + "'");
        const bool opaque = mode == "opaque" || mode == "opaque-preintegrate";
        const bool shade = opaque || mode == "shade";
        const bool preintegrate = mode == "preintegrate" || mode == "opaque-preintegrate";
        hso_accelerator a = HSO_ACCEL_NONE;
        if (accel == "octree") a = HSO_ACCEL_OCTREE;
        else if (accel == "half-skewed") a = HSO_ACCEL_HALF_SKEWED;
        else if (accel == "distance-map") a = HSO_ACCEL_DISTANCE_MAP;
        else if (accel != "none") throw UsageError("ACCEL: '" + accel + "'");
        const DatasetInfo *known = find_dataset(v.name);
        EngineSession engine(v, 1, 0, a == HSO_ACCEL_DISTANCE_MAP, simd, preintegrate);
        const char *preset = known ? (opaque ? known->opaque : known->translucent) : "ramp";
        const TransferTable table = bake_transfer_function(load_transfer_function(preset));
        const hso_transfer_function_desc tf = table.desc();
        check(hso_engine_set_transfer_function(engine.get(), &tf), "transfer function");
        std::vector<float> pixels(size_t(size) * size * 4);
        hso_image image{pixels.data(), size, size, 0, HSO_FORMAT_RGBA32F};
        hso_render_desc rd{};
        rd.camera = orbit_camera(v, 30, 20, 1.5, 30, false, known ? known->up_sign : 1.0f);
        rd.accelerator = a;
        rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
        rd.preintegrate = preintegrate ? 1 : 0;
        hso_render_stats st;
        check(hso_render(engine.get(), &rd, &image, &st), "render");  // warm-up: bakes the table
        CALLGRIND_ZERO_STATS;
        CALLGRIND_TOGGLE_COLLECT;
        check(hso_render(engine.get(), &rd, &image, &st), "render");
        CALLGRIND_TOGGLE_COLLECT;
        CALLGRIND_DUMP_STATS_AT("render");
        std::printf("rays %llu rays_hit %llu samples %llu node_visits %llu runs %llu leaps %llu\n",
                    static_cast<unsigned long long>(st.rays), static_cast<unsigned long long>(st.rays_hit),
                    static_cast<unsigned long long>(st.samples), static_cast<unsigned long long>(st.node_visits),
                    static_cast<unsigned long long>(st.runs), static_cast<unsigned long long>(st.leaps));
    } catch (const ToolError &e) {
        std::fprintf(stderr, "hso-cost-probe: %s\n", e.what());
        return e.exit_code;
    }
    return 0;
}
