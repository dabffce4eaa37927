// hso-render: render a volume file to an image.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "common/core/byte_size.h"
#include "common/core/cli.h"
#include "common/core/colormaps.h"
#include "common/core/datasets.h"
#include "common/core/engine_session.h"
#include "common/oiio/slice_stack_reader.h"
#ifdef HSO_HAVE_DICOM
#include "common/gdcm/dicom_reader.h"
#endif
#include "common/core/json_writer.h"
#include "common/core/label_table_file.h"
#include "common/core/progress.h"
#include "common/core/progress_bar.h"
#include "common/core/render_options.h"
#include "common/core/scene_transfer_function.h"
#include "common/core/transfer_function_file.h"
#include "common/oiio/image_encode.h"
#include "common/oiio/image_file.h"
#include "common/oiio/movie_file.h"
#include "common/zlib/volume_file.h"
#include "hso_render_bricks.h"

using namespace hso_tools;

namespace {

const char *kUsage = R"(usage: hso-render VOLUME [options]

VOLUME is a raw voxel file, gzip-compressed or not, named NAME_XxYxZ_TYPE.raw[.gz]
(or give --dims and --type), a NRRD (.nrrd/.nhdr), MetaImage (.mha/.mhd) or NIfTI-1
(.nii/.nii.gz) file, a DICOM series (its directory, or one .dcm file), or a directory or
printf pattern (slice_%03d.png) of TIFF/PNG slices.

volume      --dims X Y Z  --type uint8|uint16|int16|float32  --spacing X Y Z
            --series N|UID (which DICOM series of a directory holding several)
            --max-voxels N (refuse a volume, as its header claims it, of more voxels; 2^32)
transfer    --tf FILE|PRESET   (default: the dataset's preset; for --mode mip|minip a grey
                               ramp over the data's values)   --list-presets
            --opaque           (use the dataset's isosurface-like preset)
            --window W --level L  (the values L - W/2 .. L + W/2: a colormap spans them, and a
                               --tf function's control points are moved onto them)
            --colormap grey|bone|hot|viridis|inferno|magma|plasma  (the transfer function is
                               the colormap over the window, or over the data's values: opaque
                               for MIP/MinIP; for compositing a ramp from transparent at the
                               bottom to opacity 0.3 at the top)
            --labels FILE      (the volume is a label map: integer labels, each coloured by
                               FILE, a 3D Slicer colour table "index name R G B A" (0-255)
                               or an ITK-SNAP label file; nearest label, never blended;
                               labels not in FILE are transparent; not with --tf, --mode
                               mip|minip or --preintegrate)
            --label-opacity S  (1: multiplies every label's opacity, e.g. 0.3 to see inside)
camera      --azimuth DEG (0)  --elevation DEG (20)  --distance D (1.5, in bounding-box
            diagonals; below ~0.5 the camera is inside)  --fov DEG (30) | --ortho
            --pan X Y (0 0: moves the camera right by X and up by Y image heights)
            --view anterior|posterior|left|right|superior|inferior (the eye on that side of
            the patient, in the file's patient coordinates, LPS; head up, or anterior up from
            above and below; --elevation then defaults to 0, and --azimuth and --turntable
            turn about the view's up)  --up X Y Z (the image's up, world LPS)
            The volume sits in the world as its file says (NIfTI sform/qform, NRRD space
            directions, MetaImage TransformMatrix, DICOM orientation); raw files and slice
            stacks: voxel (i,j,k) at (i,j,k) * spacing, and --view takes those axes as LPS
            (with a note). Without --view or --up the orbit turns about the world's z, seen
            from +x; the datasets of ../shared/data are shown upright instead (bonsai, teapot
            and cthead are stored lying down)
            --index-orbit  (the orbit of versions up to 0.6: +x and +z for every dataset,
            cthead flipped; the cameras of hso-bench's scenes)
image       --size WxH (512x512)  -o OUT.png|.exr|.tif  (EXR/TIFF keep float RGBA32F)
            --background R,G,B,A (0,0,0,1)
rendering   --step S (0.5 voxels)  --termination A (0.99; 1 disables)  --shade
            --no-jitter (lattices start exactly at the entry; by default each pixel's start
            is offset by a fixed fraction of a step, turning wood-grain rings into noise)
            --preintegrate (classify the segment between samples from both its ends: a
            sharp transfer function keeps its thin features at a coarse step)
            --mode composite|mip|minip (composite; mip/minip: the largest/smallest value
            along each ray through the transfer function, no shading)
            --clip NX NY NZ D (keep world points with NX*x + NY*y + NZ*z + D >= 0; up to 6)
            --crop X0 X1 Y0 Y1 Z0 Z1 (keep voxels X0..X1, Y0..Y1, Z0..Z1, inclusive)
            --accel none|octree|half-skewed|distance-map (the engine's default: octree, or
            none for a MIP/MinIP of dense data, where the octree costs more than it skips)
            --leap template|exact (exact)  --resume top|stay|up-one|climb|highest (the
            fastest: highest for the octree with exact leaps and compositing, plain or
            pre-integrated, where a byte per leaf names its largest transparent octant or
            its largest octant without a transparent leaf; up-one elsewhere)
            --levels N (6)  --threads N (2)
            --simd auto|scalar|avx2|avx512 (auto: the widest this CPU and build have; every
            level gives the same image, bit for bit)
            --max-samples N (1e11, about 5 minutes on two cores; 0 = no limit): a frame that
            needs more samples stops with an error instead of running for hours
large       --max-memory SIZE (e.g. 512MiB, 8GiB: when the voxels and the engine would not
            fit SIZE, the volume is rendered in bricks, each read from the file, rendered,
            composited front to back and freed; peak memory stays under SIZE plus the
            images; raw, NRRD, MetaImage and NIfTI-1 files; a compressed one is decoded
            once into a temporary file; --termination then defaults to 1, and applies per
            brick; not with --mode mip|minip, --preintegrate, --labels, --turntable)
            --bricks N (exactly N bricks, with or without --max-memory)
            --cut voxels|work (voxels: bricks of equal voxels, the fewest for a limit;
            work: of equal expected samples under the transfer function and camera)
            --temp-dir DIR (where a compressed file's decoded copy goes: $TMPDIR or /tmp)
output      --frames N (1; reports the median)  --json  --quiet
            --turntable N  (N frames orbiting the volume from --azimuth, written to
                           OUT_0000.png, OUT_0001.png, ...; a progress bar on stderr;
                           -o OUT.gif writes one animated GIF, -o OUT.mp4 one H.264 movie
                           through ffmpeg, apt-get install ffmpeg)
            --fps N (30: the movie's frame rate)
)";

struct Options : RenderOptions {
    bool preintegrate = false;
    uint32_t turntable = 0;
    BrickCommand bricks;
    bool brick_mode() const { return bricks.max_memory || bricks.bricks; }
    uint32_t fps = 0;  // --fps (0: not given; movies play at 30)
    bool movie() const { return turntable && is_movie_path(output); }
};

std::string frame_path(const std::string &output, uint32_t frame);

// The files a run writes: OUT, or the turntable's frames (one movie file for .gif and .mp4).
std::vector<std::string> output_paths(const Options &o) {
    if (!o.turntable || o.movie()) return {o.output};
    std::vector<std::string> paths;
    for (uint32_t f = 0; f < o.turntable; ++f) paths.push_back(frame_path(o.output, f));
    return paths;
}

Options parse(int argc, char **argv) {
    Options o;
    ArgReader r(argc, argv);
    std::string a;
    while (r.next(&a)) {
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (a == "--list-presets") {
            std::printf("%-14s %-24s %s\n", "preset", "for", "shows");
            for (const Preset &p : presets()) std::printf("%-14s %-24s %s\n", p.name, p.suits, p.description);
            std::string names;
            for (const std::string &n : colormap_names()) names += (names.empty() ? "" : ", ") + n;
            std::printf("\ncolormaps (--colormap, over --window W --level L or the data's values): %s\n"
                        "--mode mip|minip without --tf: grey over the data's values\n", names.c_str());
            std::exit(0);
        } else if (a == "--labels") o.labels = r.value(a);
        else if (a == "--label-opacity") o.label_opacity = r.number(a, 0, 1e6);
        else if (a == "--preintegrate") o.preintegrate = true;
        else if (a == "--mode")
            o.mode = pick<hso_mode>(a, r.value(a), {{"composite", HSO_MODE_COMPOSITE}, {"mip", HSO_MODE_MIP},
                                                    {"minip", HSO_MODE_MINIP}});
        else if (a == "--turntable") o.turntable = r.integer(a, 1, 10000);
        else if (a == "--max-memory") o.bricks.max_memory = parse_byte_size(r.value(a), a);
        else if (a == "--bricks") o.bricks.bricks = r.integer(a, 1, 65536);
        else if (a == "--fps") o.fps = r.integer(a, 1, 120);
        else if (!read_render_option(r, a, &o)) throw UsageError("unknown option '" + a + "' (see --help)");
    }
    finish_render_options(&o);
    if (o.mode != HSO_MODE_COMPOSITE && (o.shade || o.preintegrate))
        throw UsageError(std::string("--mode ") + (o.mode == HSO_MODE_MIP ? "mip" : "minip") + " takes neither " +
                         (o.shade ? "--shade" : "--preintegrate") + " (a projection has no lighting and no segments)");
    if (!o.labels.empty() && (!o.tf.empty() || o.opaque))
        throw UsageError("--labels FILE colours the labels; it takes no --tf or --opaque");
    if (!o.labels.empty() && (!o.colormap.empty() || o.has_window))
        throw UsageError("--labels FILE colours the labels; it takes no --colormap or --window");
    if (!o.labels.empty() && (o.mode != HSO_MODE_COMPOSITE || o.preintegrate))
        throw UsageError(std::string("--labels takes neither ") + (o.preintegrate ? "--preintegrate" : "--mode mip|minip") +
                         " (labels have no order to project and no blend to pre-integrate)");
    if (o.label_opacity != 1.0 && o.labels.empty()) throw UsageError("--label-opacity needs --labels FILE");
    if (!o.brick_mode() && (!o.cut.empty() || !o.temp_dir.empty()))
        throw UsageError(std::string(o.cut.empty() ? "--temp-dir" : "--cut") + " is for brick rendering: give --max-memory SIZE or --bricks N");
    if (o.brick_mode()) {
        const char *refused = o.mode != HSO_MODE_COMPOSITE ? "--mode mip|minip"
                              : o.preintegrate           ? "--preintegrate"
                              : !o.labels.empty()        ? "--labels"
                              : o.turntable              ? "--turntable"
                              : o.frames > 1             ? "--frames"
                                                         : nullptr;
        if (refused)
            throw UsageError(std::string(refused) + " is not available with --max-memory or --bricks (a projection, a "
                             "pre-integrated segment or a label's nearest voxel spans bricks; a turntable or repeated "
                             "frames would read every brick again)");
    }
    if (!o.turntable && image_extension(o.output) == "mp4")
        throw UsageError(o.output + ": an MP4 is a movie; add --turntable N (or write .png)");
    if (!o.output.empty() && !o.movie()) check_image_path(o.output);
    if (o.turntable && o.output.empty()) throw UsageError("--turntable needs -o OUT.png to name the frames");
    if (o.turntable && o.frames > 1) throw UsageError("--turntable renders each frame once; drop --frames");
    if (o.fps && !o.movie()) throw UsageError("--fps is the frame rate of a movie: --turntable N -o OUT.gif|OUT.mp4");
    // Every output's path and format (with the real size) are checked before the volume is even
    // read, so a bad output fails at once instead of after the render.
    if (o.movie()) check_movie_output(o.output);
    else if (!o.output.empty()) check_image_outputs(output_paths(o), o.width, o.height, wants_float_pixels(o.output));
    return o;
}

void report_load(double fraction, void *) {
    (void)fraction;  // SlowPhaseNote reports slow loads; nothing per chunk
}

// OUT.png -> OUT_0007.png: the frame number goes before the extension.
std::string frame_path(const std::string &output, uint32_t frame) {
    const size_t dot = output.find_last_of('.');
    char number[16];
    std::snprintf(number, sizeof number, "_%04u", frame);
    return output.substr(0, dot) + number + output.substr(dot);
}

int run(int argc, char **argv) {
    enable_slice_stacks();
#ifdef HSO_HAVE_DICOM
    enable_dicom();
#endif
    const Options o = parse(argc, argv);
    if (o.brick_mode()) return render_in_bricks(o, o.bricks);
    VolumeFile volume = [&] {
        SlowPhaseNote note("loading " + o.volume_path);
        return load_volume(o.volume_path, o.overrides, report_load, nullptr);
    }();
    for (int axis = 0; o.crop && axis < 3; ++axis)
        if (o.crop_box[2 * axis + 1] >= volume.dims[axis])
            throw UsageError(std::string("--crop: the last ") + "xyz"[axis] + " voxel " +
                             std::to_string(o.crop_box[2 * axis + 1]) + " is outside the volume (" +
                             std::to_string(volume.dims[axis]) + " voxels along " + "xyz"[axis] + ")");
    const DatasetInfo *known = find_dataset(volume.name);
    // A preset or file is read (and refused) before the build; a colormap waits for the values.
    std::unique_ptr<SceneTransfer> scene_tf;
    if (o.labels.empty()) scene_tf = std::make_unique<SceneTransfer>(transfer_choice(o, o.mode), known);
    const LabelTable labels = o.labels.empty() ? LabelTable{} : load_label_table(o.labels, o.label_opacity);
    if (!o.labels.empty() && labels.visible == 0) volume.notes.push_back(o.labels + ": no label is visible (every opacity is 0)");

    const bool use_dm = o.accel == HSO_ACCEL_DISTANCE_MAP;
    const double t_create = seconds_now();
    std::unique_ptr<EngineSession> session;
    {
        SlowPhaseNote note("building octrees");
        session = std::make_unique<EngineSession>(volume, o.threads, o.levels, use_dm, o.simd, o.preintegrate);
    }
    const double create_ms = (seconds_now() - t_create) * 1e3;
    // Fitted to the voxels' values (the engine found their range while building), so a far
    // control point does not smear the table; its notes are printed with the volume's.
    const hso_engine_info built = session->info();
    std::string tf_name = o.labels, tf_description;
    TransferTable table;
    if (scene_tf) {
        tf_name = scene_tf->source();
        table = scene_tf->table(built.value_min, built.value_max, &volume.notes, &tf_description);
    }
    const hso_transfer_function_desc tfd = o.labels.empty() ? table.desc() : labels.desc();
    const double t_tf = seconds_now();
    {
        SlowPhaseNote note(use_dm ? "building the distance map" : "setting the transfer function");
        check(hso_engine_set_transfer_function(session->get(), &tfd), "transfer function " + tf_name);
    }
    const double tf_ms = (seconds_now() - t_tf) * 1e3;

    // For --json's orbit_up (the index orbit's is the default base's).
    const OrbitBase base = o.index_orbit ? OrbitBase{} : scene_orbit_base(volume, o.view, o.has_up ? o.up : nullptr);
    const std::string note = view_note(o, volume);
    if (!note.empty()) volume.notes.push_back(note);
    auto camera_at = [&](double azimuth) { return render_camera(o, volume, azimuth); };
    hso_render_desc rd = render_desc(o, camera_at(o.azimuth));
    rd.preintegrate = o.preintegrate ? 1 : 0;
    rd.mode = o.mode;

    const bool is_float = !o.output.empty() && wants_float_pixels(o.output);
    hso_image image{};
    image.width = o.width;
    image.height = o.height;
    image.format = is_float ? HSO_FORMAT_RGBA32F : HSO_FORMAT_RGBA8;
    std::vector<float> pixels(size_t(o.width) * o.height * (is_float ? 4 : 1));
    image.pixels = pixels.data();

    std::vector<double> times;
    hso_render_stats stats{};
    if (o.turntable) {
        // Equal azimuth steps over a full circle; frame 0 is the --azimuth view.
        ProgressBar bar("turntable", o.turntable, !o.quiet);
        bar.update(0);
        std::unique_ptr<MovieWriter> movie;
        if (o.movie()) movie = std::make_unique<MovieWriter>(o.output, o.width, o.height, o.fps ? o.fps : 30);
        for (uint32_t f = 0; f < o.turntable; ++f) {
            rd.camera = camera_at(o.azimuth + 360.0 * f / o.turntable);
            check_render(hso_render(session->get(), &rd, &image, &stats), o.max_samples, volume);
            times.push_back(double(stats.nanoseconds) * 1e-6);
            if (movie) movie->add_frame(pixels.data());
            else write_image(frame_path(o.output, f), o.width, o.height, pixels.data(), is_float);
            bar.update(f + 1);
        }
        if (movie) movie->finish();
    } else {
        for (uint32_t f = 0; f < o.frames; ++f) {
            check_render(hso_render(session->get(), &rd, &image, &stats), o.max_samples, volume);
            times.push_back(double(stats.nanoseconds) * 1e-6);
        }
        if (!o.output.empty()) write_image(o.output, o.width, o.height, pixels.data(), is_float);
    }

    const hso_engine_info info = session->info();
    const hso_memory_requirements &req = session->requirements();
    if (o.json) {
        JsonWriter j;
        j.begin_object();
        j.value("dataset", volume.name).value("file", volume.path);
        j.begin_array("dims");
        for (uint32_t d : volume.dims) j.value(nullptr, d);
        j.end_array();
        j.value("type", voxel_type_name(volume.type));
        j.begin_object("orientation").value("from_file", volume.orientation.given)
            .value("source", volume.orientation.source).value("axes", axis_codes(volume.orientation));
        j.begin_array("direction");  // row-major, as hso_volume_desc.direction
        for (const auto &row : volume.orientation.direction)
            for (double x : row) j.value(nullptr, x);
        j.end_array().begin_array("origin");
        for (double x : volume.orientation.origin) j.value(nullptr, x);
        j.end_array().end_object();
        j.begin_object("settings")
            .value("width", o.width).value("height", o.height)
            .value("projection", o.ortho ? "orthographic" : "perspective")
            .value("azimuth", o.azimuth).value("elevation", o.elevation).value("distance", o.distance)
            .value("fov", o.fov).value("pan_x", o.pan[0]).value("pan_y", o.pan[1]).value("view", o.view);
        j.begin_array("orbit_up");  // what --azimuth turns about (--index-orbit: before cthead's flip)
        for (double x : base.up) j.value(nullptr, x);
        j.end_array();
        j.value("step", double(o.step))
            .value("termination", double(o.termination))
            .value("shade", o.shade).value("tf", scene_tf ? scene_tf->name() : std::string())
            .value("colormap", scene_tf && scene_tf->name().empty() ? (o.colormap.empty() ? "grey" : o.colormap) : "")
            .value("transfer_function", tf_description).value("accel", accel_name(o.accel))
            .value("leap", o.leap == HSO_LEAP_TEMPLATE ? "template" : "exact")
            .value("resume", resume_name(o.resume))
            .value("jitter", o.jitter).value("preintegrate", o.preintegrate).value("max_samples", o.max_samples)
            .value("mode", o.mode == HSO_MODE_MIP ? "mip" : (o.mode == HSO_MODE_MINIP ? "minip" : "composite"))
            .value("levels", info.octree_levels).value("threads", o.threads)
            .value("simd_requested", simd_name(o.simd)).value("simd", simd_name(info.simd))
            .value("simd_lanes", info.simd_lanes).value("frames", o.frames)
            .value("turntable", o.turntable);
        if (!o.labels.empty()) {
            j.begin_object("labels")
                .value("file", o.labels).value("entries", uint64_t(labels.rgba.size() / 4))
                .value("listed", labels.listed).value("visible", labels.visible)
                .value("opacity_scale", o.label_opacity)
                .end_object();
        }
        j.begin_array("clip_planes");
        for (const auto &p : o.clip_planes) {
            j.begin_array();
            for (float x : p) j.value(nullptr, double(x));
            j.end_array();
        }
        j.end_array();
        if (o.crop) {
            j.begin_array("crop");
            for (uint32_t c : o.crop_box) j.value(nullptr, c);
            j.end_array();
        }
        j.end_object();
        j.begin_object("memory_bytes")
            .value("total", uint64_t(req.size)).value("octree", uint64_t(req.octree_bytes))
            .value("half_skewed", uint64_t(req.half_skewed_bytes)).value("templates", uint64_t(req.template_bytes))
            .value("transfer_function", uint64_t(req.transfer_function_bytes))
            .value("distance_map", uint64_t(req.distance_map_bytes)).value("scratch", uint64_t(req.scratch_bytes))
            .end_object();
        j.begin_object("timings_ms")
            .value("create", create_ms).value("octree_build", double(info.octree_build_ns) * 1e-6)
            .value("half_skewed_build", double(info.half_skewed_build_ns) * 1e-6)
            .value("transfer_function", tf_ms).value("transfer_function_tables", double(info.transfer_function_ns) * 1e-6)
            .value("distance_map_build", double(info.distance_map_ns) * 1e-6)
            .value("render_median", median(times)).value("render_min", *std::min_element(times.begin(), times.end()));
        j.begin_array("render_frames");
        for (double t : times) j.value(nullptr, t);
        j.end_array().end_object();
        j.begin_object("stats")
            .value("rays", stats.rays).value("rays_hit", stats.rays_hit).value("lattice_points", stats.lattice_points)
            .value("samples", stats.samples).value("node_visits", stats.node_visits)
            .value("level_shifts", stats.level_shifts_down + stats.level_shifts_up)
            .value("level_shifts_down", stats.level_shifts_down).value("level_shifts_up", stats.level_shifts_up)
            .value("leaps", stats.leaps).value("skipped", stats.skipped).value("runs", stats.runs)
            .value("terminated", stats.terminated)
            .end_object();
        j.begin_array("notes");
        for (const std::string &note : volume.notes) j.value(nullptr, note);
        j.end_array();
        j.value("output", o.output);
        j.begin_array("outputs");
        if (o.movie())
            j.value(nullptr, o.output);
        else if (o.turntable)
            for (uint32_t f = 0; f < o.turntable; ++f) j.value(nullptr, frame_path(o.output, f));
        else if (!o.output.empty())
            j.value(nullptr, o.output);
        j.end_array();
        j.end_object();
        std::printf("%s\n", j.str().c_str());
    } else if (!o.quiet) {
        if (o.movie())
            std::printf("%s %ux%u %s: %u turntable frames, %.1f ms median -> %s\n", volume.name.c_str(), o.width,
                        o.height, accel_name(o.accel), o.turntable, median(times), o.output.c_str());
        else if (o.turntable)
            std::printf("%s %ux%u %s: %u turntable frames, %.1f ms median -> %s .. %s\n", volume.name.c_str(),
                        o.width, o.height, accel_name(o.accel), o.turntable, median(times),
                        frame_path(o.output, 0).c_str(), frame_path(o.output, o.turntable - 1).c_str());
        else
            std::printf("%s %ux%u %s: %.1f ms (median of %u), %llu samples%s%s\n", volume.name.c_str(), o.width,
                        o.height, accel_name(o.accel), median(times), o.frames,
                        static_cast<unsigned long long>(stats.samples), o.output.empty() ? "" : " -> ",
                        o.output.c_str());
        for (const std::string &note : volume.notes) std::fprintf(stderr, "hso-render: note: %s\n", note.c_str());
        if (o.output.empty())
            std::fprintf(stderr, "hso-render: note: no -o given, so the image was not written (-o OUT.png keeps it; "
                                 "hso-view shows a volume interactively)\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-render", run, argc, argv); }
