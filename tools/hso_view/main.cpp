// hso-view: look at a volume in the browser. Reads the volume as hso-render does, builds one
// engine, and serves a page (page/) that orbits, zooms and pans the view and edits the transfer
// function over the volume's histogram, with frames rendered here and streamed as PNG/JPEG.
// See frame_renderer.h for how newer frames cancel older ones, view_server.h for the HTTP side.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "common/core/cli.h"
#include "common/core/datasets.h"
#ifdef HSO_HAVE_DICOM
#include "common/gdcm/dicom_reader.h"
#endif
#include "common/core/json_writer.h"
#include "common/core/label_table_file.h"
#include "common/core/orientation.h"
#include "common/core/progress.h"
#include "common/core/render_options.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/core/volume_statistics.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_file.h"
#include "frame_renderer.h"
#include "preset_fit.h"
#include "slice_panes.h"
#include "view_server.h"

extern char **environ;

using namespace hso_tools;
using namespace hso_view;

namespace {

const char *kUsage = R"(usage: hso-view VOLUME [options]

Shows VOLUME (any volume hso-render reads) in a web browser: drag to orbit, wheel to zoom,
shift-drag to pan; edit the transfer function over the volume's histogram, window and level;
composite, MIP or MinIP; clip planes and a crop box; the six anatomical views; three slice
panes with a linked crosshair. Frames render here and stream to the page, a coarse one first,
then finer; the page copies the hso-render command of the frame in view and saves its PNG.

volume      --dims X Y Z  --type uint8|uint16|int16|float32  --spacing X Y Z  --series N|UID
            --max-voxels N  (as hso-render)
            --tf FILE|PRESET  (the function the page starts with; default: the dataset's preset)
            --labels FILE  (the volume is a label map, coloured by FILE, a 3D Slicer colour
                           table or ITK-SNAP label file, as hso-render --labels; the page lists
                           the labels, each with its colour, and shows or hides each one)
            --label-opacity S  (1: the opacity scale the page starts with)
server      --port N (8080; 0 = any free port)  --bind ADDR (127.0.0.1)
            --no-browser  (print the URL only; otherwise xdg-open opens it)
limits      --max-connections N (256; one more is closed at once)  --idle-timeout S (10: a
            connection with no request begun is closed)  --request-deadline S (20: a request's
            header and body must arrive within it)
rendering   --threads N (2)
)";

struct Options {
    // The volume, --dims/--type/--spacing, --tf, --labels, --label-opacity and --threads, with
    // hso-render's defaults: hso-render renders the frames the page shows.
    RenderOptions scene;
    std::string bind = "127.0.0.1";
    std::vector<std::string> volume_args;  // the path and overrides, for the page's commands
    int port = 8080;
    ServerLimits limits;
    bool browser = true;
};

Options parse(int argc, char **argv) {
    Options o;
    ArgReader r(argc, argv);
    std::string a;
    while (r.next(&a)) {
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (read_volume_option(r, a, &o.scene.overrides, &o.volume_args)) {
        } else if (a == "--tf") o.scene.tf = r.value(a);
        else if (a == "--labels") o.scene.labels = r.value(a);
        else if (a == "--label-opacity") o.scene.label_opacity = r.number(a, 0, 1e6);
        else if (a == "--port") o.port = int(r.integer(a, 0, 65535));
        else if (a == "--bind") o.bind = r.value(a);
        else if (a == "--no-browser") o.browser = false;
        else if (a == "--max-connections") o.limits.max_connections = r.integer(a, 1, 4096);
        else if (a == "--idle-timeout")
            o.limits.idle_timeout = std::chrono::milliseconds(long(r.number(a, 0.1, 3600) * 1e3));
        else if (a == "--request-deadline")
            o.limits.request_deadline = std::chrono::milliseconds(long(r.number(a, 0.1, 3600) * 1e3));
        else if (a == "--threads") o.scene.threads = r.integer(a, 1, HSO_MAX_WORKERS);
        else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "' (see --help)");
        else if (o.scene.volume_path.empty()) o.scene.volume_path = a;
        else throw UsageError("more than one volume given: '" + o.scene.volume_path + "' and '" + a + "'");
    }
    const RenderOptions &s = o.scene;
    if (s.volume_path.empty()) throw UsageError("no volume given (see --help)");
    if (!s.labels.empty() && !s.tf.empty()) throw UsageError("--labels FILE colours the labels; it takes no --tf");
    if (s.label_opacity != RenderOptions().label_opacity && s.labels.empty())
        throw UsageError("--label-opacity needs --labels FILE");
    // Absolute, so the page's commands work from any directory.
    o.volume_args.insert(o.volume_args.begin(), std::filesystem::absolute(o.scene.volume_path).lexically_normal().string());
    return o;
}

// The double nearest the float's shortest text (0.9f as 0.9, not 0.899999976): the page shows
// and sends back the numbers the preset was written with, which read back as the same floats.
double tidy(float v) {
    char text[32];
    const auto r = std::to_chars(text, text + sizeof text - 1, v);
    *r.ptr = '\0';
    return std::strtod(text, nullptr);
}

void write_points(JsonWriter &j, const std::vector<ControlPoint> &points) {
    j.begin_array("points");
    for (const ControlPoint &p : points) {
        j.begin_array();
        j.value(nullptr, p.scalar);
        for (float c : p.rgba) j.value(nullptr, tidy(c));
        j.end_array();
    }
    j.end_array();
}

void write_vector(JsonWriter &j, const char *name, const double v[3]) {
    j.begin_array(name);
    for (int a = 0; a < 3; ++a) j.value(nullptr, v[a]);
    j.end_array();
}

// Where the volume sits in the world: the patient frame (if any), the box's centre, diagonal
// and corners (the page aims clip planes with them), and the slice panes.
void write_geometry(JsonWriter &j, const VolumeFile &v) {
    j.begin_object("orientation").value("patient", v.orientation.given).value("source", v.orientation.source)
        .value("axes", axis_codes(v.orientation)).end_object();
    double centre[3], diagonal = 0;
    world_centre(v, centre, &diagonal);
    j.begin_object("box");
    write_vector(j, "centre", centre);
    j.value("diagonal", diagonal).begin_array("corners");
    for (int c = 0; c < 8; ++c) {
        double voxel[3], world[3];
        for (int a = 0; a < 3; ++a) voxel[a] = (c >> a & 1) ? v.dims[a] - 0.5 : -0.5;
        voxel_world(v, voxel, world);
        write_vector(j, nullptr, world);
    }
    j.end_array().end_object();
    j.begin_array("panes");
    for (const SlicePane &p : slice_panes(v)) {
        j.begin_object().value("name", p.name).value("normal", p.normal).value("across", p.across)
            .value("down", p.down).value("across_flip", p.across_flip).value("down_flip", p.down_flip)
            .value("left", p.left).value("right", p.right).value("top", p.top).value("bottom", p.bottom).end_object();
    }
    j.end_array();
}

void write_labels(JsonWriter &j, const LabelTable &table, const std::string &file, double opacity) {
    j.begin_object("labels").value("file", file).value("opacity", opacity).begin_array("entries");
    for (const LabelEntry &e : table.entries) {
        j.begin_object().value("label", e.label).value("name", e.name).value("visible", e.visible);
        j.begin_array("rgba");
        for (float c : e.rgba) j.value(nullptr, tidy(c));
        j.end_array().end_object();
    }
    j.end_array().end_object();
}

const char *fit_name(PresetFit f) { return f == PresetFit::own ? "own" : f == PresetFit::fits ? "fits" : "other"; }

// GET /api/info: what the page needs to draw its controls.
std::string info_json(const VolumeFile &v, const hso_engine_info &built, const std::string &tf_name,
                      const std::vector<ControlPoint> &tf_points, const DatasetInfo *known, uint32_t threads,
                      const LabelTable *labels, const std::string &labels_file, double label_opacity) {
    const VolumeStatistics stats = volume_statistics(v, 256);
    JsonWriter j;
    j.begin_object();
    j.value("name", v.name).value("path", v.path).value("format", v.format).value("type", voxel_type_name(v.type));
    j.begin_array("dims");
    for (uint32_t d : v.dims) j.value(nullptr, d);
    j.end_array().begin_array("spacing");
    for (float s : v.spacing) j.value(nullptr, double(s));
    j.end_array();
    j.value("value_min", double(built.value_min)).value("value_max", double(built.value_max));
    j.value("threads", threads).value("max_side", kMaxFrameSide);
    write_geometry(j, v);
    j.begin_array("histogram");  // [lo, hi, count] per bin, values inclusive
    for (const HistogramBin &b : stats.bins) {
        j.begin_array();
        j.value(nullptr, b.lo).value(nullptr, b.hi).value(nullptr, b.count);
        j.end_array();
    }
    j.end_array();
    if (labels) {
        write_labels(j, *labels, labels_file, label_opacity);
    } else {
        j.begin_object("initial").value("name", tf_name);
        write_points(j, tf_points);
        j.end_object();
        j.value("value_kind", value_kind(v, stats));
        j.begin_array("presets");
        for (const Preset &p : presets()) {
            const std::vector<ControlPoint> points = load_transfer_function(p.name);
            j.begin_object().value("name", p.name).value("description", p.description)
                .value("fit", fit_name(preset_fit(p, points, v, stats, known)));
            write_points(j, points);
            j.end_object();
        }
        j.end_array();
    }
    j.begin_array("notes");
    for (const std::string &n : v.notes) j.value(nullptr, n);
    j.end_array();
    j.end_object();
    return j.str();
}

// xdg-open in the background; a machine without a desktop just keeps the printed URL.
void open_browser(const std::string &url) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
        std::fprintf(stderr, "hso-view: no display here, so no browser was started: open the URL above "
                             "(from another machine: ssh -L PORT:127.0.0.1:PORT this-host)\n");
        return;
    }
    const char *args[] = {"xdg-open", url.c_str(), nullptr};
    pid_t pid = 0;
    if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char *const *>(args), environ) != 0) {
        std::fprintf(stderr, "hso-view: could not run xdg-open; open the URL above in a browser\n");
        return;
    }
    std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();  // reap it, whenever it exits
}

int run(int argc, char **argv) {
    enable_slice_stacks();
#ifdef HSO_HAVE_DICOM
    enable_dicom();
#endif
    const Options o = parse(argc, argv);
    // SIGINT and SIGTERM are taken by one thread with sigwait (below), so the server stops
    // cleanly, outside any signal handler; every thread started from here inherits the mask.
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    const RenderOptions &scene = o.scene;
    const bool labels = !scene.labels.empty();
    const LabelTable label_table = labels ? load_label_table(scene.labels) : LabelTable{};  // refused before the read
    VolumeFile volume = [&] {
        SlowPhaseNote note("loading " + scene.volume_path);
        return load_volume(scene.volume_path, scene.overrides);
    }();
    for (const std::string &note : volume.notes) std::fprintf(stderr, "hso-view: note: %s\n", note.c_str());
    const DatasetInfo *known = find_dataset(volume.name);
    // hso-render's choice of function (--tf, else the dataset's preset, else ramp), read (and
    // refused) before the build as hso-render reads it.
    std::unique_ptr<SceneTransfer> scene_tf;
    if (!labels) scene_tf = std::make_unique<SceneTransfer>(transfer_choice(scene, HSO_MODE_COMPOSITE), known);

    std::unique_ptr<FrameRenderer> renderer;
    {
        SlowPhaseNote note("building octrees");
        renderer = std::make_unique<FrameRenderer>(volume, scene.threads, labels);
    }
    // The page starts from the function's own control points (a preset or file: the values'
    // range moves none of them); it fits them to that range with each frame's table.
    const hso_engine_info built = renderer->info();
    const std::string tf_name = scene_tf ? scene_tf->name() : "";
    const std::vector<ControlPoint> tf_points =
        scene_tf ? scene_tf->points(built.value_min, built.value_max) : std::vector<ControlPoint>{};
    ServerSettings settings;
    settings.bind = o.bind;
    settings.port = o.port;
    settings.token = random_token();
    settings.info_json = info_json(volume, built, tf_name, tf_points, known, scene.threads,
                                   labels ? &label_table : nullptr, scene.labels, scene.label_opacity);
    settings.source = VolumeSource{o.volume_args, scene.threads, labels};
    for (int a = 0; a < 3; ++a) settings.shape.dims[a] = volume.dims[a];
    settings.shape.labels = labels;
    settings.limits = o.limits;
    const bool loopback = o.bind == "127.0.0.1" || o.bind == "localhost" || o.bind == "::1";
    std::string host = loopback ? (o.bind == "::1" ? "[::1]" : "127.0.0.1") : o.bind;
    if (o.bind == "0.0.0.0" || o.bind == "::") {  // every address: name the machine instead
        char name[256] = {};
        host = gethostname(name, sizeof name - 1) == 0 && name[0] ? name : "THIS-HOST";
        settings.extra_hosts.push_back(host);  // the URL's host must pass the Host check
    } else if (host.find(':') != std::string::npos && host[0] != '[') {
        host = "[" + host + "]";  // an IPv6 address in a URL
    }
    ViewServer server(*renderer, settings);
    const int port = server.bind();
    if (!loopback)
        std::fprintf(stderr, "hso-view: warning: listening on %s, not only this machine: anyone who can reach it "
                             "and has the URL (with its token) can view the volume and use this machine's CPU\n",
                     o.bind.c_str());
    const std::string url = "http://" + host + ":" + std::to_string(port) + "/?token=" + settings.token;
    std::printf("hso-view: %s (%ux%ux%u %s) at %s\n", volume.name.c_str(), volume.dims[0], volume.dims[1],
                volume.dims[2], voxel_type_name(volume.type), url.c_str());
    std::printf("hso-view: Ctrl-C stops it\n");
    std::fflush(stdout);
    if (o.browser) open_browser(url);

    std::thread stopper([&] {
        int sig = 0;
        sigwait(&stop_signals, &sig);
        if (sig != 0) server.stop();
    });
    const bool ok = server.run();
    // run() also returns when the server fails; wake the stopper so it can be joined.
    pthread_kill(stopper.native_handle(), SIGTERM);
    stopper.join();
    if (!ok) throw ToolError("the HTTP server stopped with an error");
    std::printf("hso-view: stopped\n");
    return 0;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-view", run, argc, argv); }
