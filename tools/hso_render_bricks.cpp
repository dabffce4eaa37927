#include "hso_render_bricks.h"

#include <cstdio>
#include <vector>

#include "common/core/byte_size.h"
#include "common/core/datasets.h"
#include "common/core/json_writer.h"
#include "common/core/progress.h"
#include "common/core/progress_bar.h"
#include "common/core/scene_transfer_function.h"
#include "common/core/transfer_function_file.h"
#include "common/oiio/image_file.h"
#include "common/zlib/brick_render.h"

namespace hso_tools {

namespace {

void box_json(JsonWriter &j, const char *key, const VoxelBox &b) {
    j.begin_array(key);
    for (int a = 0; a < 3; ++a) j.value(nullptr, b.first[a]).value(nullptr, b.end[a]);
    j.end_array();
}

}  // namespace

int render_in_bricks(const RenderOptions &o, const BrickCommand &command) {
    BrickSettings settings;
    settings.max_memory = command.max_memory;
    settings.bricks = command.bricks;
    settings.cut_by_work = o.cut == "work";
    settings.temp_dir = o.temp_dir;
    settings.workers = o.threads;
    settings.levels = o.levels;
    settings.simd = o.simd;
    settings.distance_map = o.accel == HSO_ACCEL_DISTANCE_MAP;
    std::unique_ptr<ProgressBar> bar;
    settings.progress = [&](uint32_t done, uint32_t total) {
        if (!bar) bar = std::make_unique<ProgressBar>("bricks", total, !o.quiet && !o.json);
        bar->update(done);
    };
    std::vector<std::string> copy_notes;
    settings.note = [&](const std::string &note) {
        if (!o.quiet && !o.json) std::fprintf(stderr, "hso-render: note: %s\n", note.c_str());
        copy_notes.push_back(note);
    };
    const double start = seconds_now();
    std::unique_ptr<BrickRenderer> renderer;
    {
        SlowPhaseNote note("reading " + o.volume_path + " once (value range and work grid)", !o.quiet);
        renderer = std::make_unique<BrickRenderer>(o.volume_path, o.overrides, settings);
    }
    VolumeFile whole = renderer->volume();
    for (int axis = 0; o.crop && axis < 3; ++axis)
        if (o.crop_box[2 * axis + 1] >= whole.dims[axis])
            throw UsageError(std::string("--crop: the last ") + "xyz"[axis] + " voxel " +
                             std::to_string(o.crop_box[2 * axis + 1]) + " is outside the volume (" +
                             std::to_string(whole.dims[axis]) + " voxels along " + "xyz"[axis] + ")");
    const BrickReport &report = renderer->report();
    if (o.json) whole.notes.insert(whole.notes.begin(), copy_notes.begin(), copy_notes.end());
    // hso-render's transfer function, fitted to the whole volume's values.
    const SceneTransfer scene_tf(transfer_choice(o, HSO_MODE_COMPOSITE), find_dataset(whole.name));
    float value_min, value_max;
    renderer->value_range(&value_min, &value_max);
    const std::string tf_name = scene_tf.source();
    std::string tf_description;
    const TransferTable table = scene_tf.table(value_min, value_max, &whole.notes, &tf_description);
    const std::string view = view_note(o, whole);
    if (!view.empty()) whole.notes.push_back(view);

    RenderOptions scene = o;
    if (!o.has_termination) scene.termination = 1.0f;  // each brick terminates on its own opacity
    const hso_render_desc rd = render_desc(scene, render_camera(scene, whole, o.azimuth));
    std::vector<float> pixels(size_t(o.width) * o.height * 4);
    renderer->render(table.desc(), rd, o.width, o.height, pixels.data());
    bar.reset();
    const bool is_float = !o.output.empty() && wants_float_pixels(o.output);
    if (!o.output.empty()) {
        if (is_float) {
            write_image(o.output, o.width, o.height, pixels.data(), true);
        } else {
            std::vector<unsigned char> bytes(pixels.size());
            rgba8_from_float(pixels.data(), pixels.size(), bytes.data());
            write_image(o.output, o.width, o.height, bytes.data(), false);
        }
    }
    const double total_ms = (seconds_now() - start) * 1e3;

    double load_ms = 0, create_ms = 0;
    for (const BrickRun &r : report.bricks) {
        load_ms += r.load_ms;
        create_ms += r.create_ms;
    }
    const hso_render_stats &stats = report.totals;
    if (o.json) {
        JsonWriter j;
        j.begin_object();
        j.value("dataset", whole.name).value("file", whole.path);
        j.begin_array("dims");
        for (uint32_t d : whole.dims) j.value(nullptr, d);
        j.end_array();
        j.value("type", voxel_type_name(whole.type));
        j.begin_object("settings")
            .value("width", o.width).value("height", o.height)
            .value("projection", o.ortho ? "orthographic" : "perspective")
            .value("azimuth", o.azimuth).value("elevation", o.elevation).value("distance", o.distance)
            .value("view", o.view).value("step", double(o.step)).value("termination", double(scene.termination))
            .value("shade", o.shade).value("tf", scene_tf.name())
            .value("colormap", scene_tf.name().empty() ? (o.colormap.empty() ? "grey" : o.colormap) : "")
            .value("transfer_function", tf_description).value("accel", accel_name(o.accel))
            .value("threads", o.threads).value("max_memory", command.max_memory).value("bricks_asked", command.bricks)
            .value("cut", settings.cut_by_work ? "work" : "voxels")
            .end_object();
        j.begin_object("stats")
            .value("rays", stats.rays).value("rays_hit", stats.rays_hit).value("lattice_points", stats.lattice_points)
            .value("samples", stats.samples).value("node_visits", stats.node_visits).value("skipped", stats.skipped)
            .value("terminated", stats.terminated)
            .end_object();
        j.begin_object("timings_ms")
            .value("total", total_ms).value("scan", report.scan_ms).value("load", load_ms).value("create", create_ms)
            .value("render", double(stats.nanoseconds) * 1e-6)
            .end_object();
        j.begin_object("memory_bytes")
            .value("limit", report.memory_limit).value("baseline", report.baseline_bytes)
            .value("brick_budget", report.brick_budget).value("largest_brick", report.largest_brick_bytes)
            .value("work_grid", report.work_grid_bytes).value("images", report.image_bytes)
            .value("peak_resident", report.peak_resident_bytes)
            .end_object();
        j.begin_object("compressed_input").value("decoded_copy", report.decoded_copy);
        if (report.decoded_copy)
            j.value("directory", report.copy_dir).value("copy_bytes", report.copy_bytes)
                .value("directory_in_memory", report.copy_in_memory);
        j.value("scan_bytes_read", report.scan_bytes_read).end_object();
        j.value("brick_count", uint64_t(report.bricks.size()))
            .value("work_balance", report.work_balance)
            .value("estimated_balance", report.estimated_balance);
        j.begin_array("bricks");
        for (const BrickRun &r : report.bricks) {
            j.begin_object();
            box_json(j, "owned", r.brick.owned);
            box_json(j, "stored", r.brick.stored);
            j.value("voxel_bytes", r.voxel_bytes).value("engine_bytes", r.engine_bytes)
                .value("file_bytes_read", r.file_bytes_read).value("gap_bytes_read", r.gap_bytes)
                .value("payload_span_bytes", r.payload_span)
                .value("estimated_work", r.estimated_work).value("samples", r.stats.samples)
                .value("lattice_points", r.stats.lattice_points).value("load_ms", r.load_ms)
                .value("create_ms", r.create_ms).value("render_ms", r.render_ms);
            j.end_object();
        }
        j.end_array();
        j.begin_array("order");
        for (int b : report.order) j.value(nullptr, uint64_t(b));
        j.end_array();
        j.begin_array("notes");
        for (const std::string &note : whole.notes) j.value(nullptr, note);
        j.end_array();
        j.value("output", o.output);
        j.end_object();
        std::printf("%s\n", j.str().c_str());
    } else if (!o.quiet) {
        std::printf("%s %ux%u, %zu bricks (%s cut): %.1f ms (read %.1f, build %.1f, render %.1f), %llu samples, work "
                    "balance %.2f, peak memory %s%s%s\n",
                    whole.name.c_str(), o.width, o.height, report.bricks.size(),
                    settings.cut_by_work ? "work" : "voxel", total_ms, report.scan_ms + load_ms, create_ms,
                    double(stats.nanoseconds) * 1e-6, static_cast<unsigned long long>(stats.samples),
                    report.work_balance, byte_size_text(report.peak_resident_bytes).c_str(),
                    o.output.empty() ? "" : " -> ", o.output.c_str());
        for (const std::string &note : whole.notes) std::fprintf(stderr, "hso-render: note: %s\n", note.c_str());
    }
    return 0;
}

}  // namespace hso_tools
