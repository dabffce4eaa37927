#include "common/core/render_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/core/datasets.h"

namespace hso_tools {

bool read_render_option(ArgReader &r, const std::string &a, RenderOptions *o) {
    if (read_volume_option(r, a, &o->overrides)) {
    } else if (a == "--tf") o->tf = r.value(a);
    else if (a == "--colormap") o->colormap = r.value(a);
    else if (a == "--window") {
        o->window = r.number(a, 1e-30, 1e30);
        o->has_window = true;
    } else if (a == "--level") {
        o->level = r.number(a, -1e30, 1e30);
        o->has_level = true;
    }
    else if (a == "--opaque") o->opaque = true;
    else if (a == "--azimuth") o->azimuth = r.number(a, -1e6, 1e6);
    else if (a == "--elevation") {
        o->elevation = r.number(a, -1e6, 1e6);
        o->has_elevation = true;
    } else if (a == "--view") {
        o->view = r.value(a);
        orbit_base(o->view, nullptr);  // refused here, before the volume is read
    } else if (a == "--up") {
        for (double &x : o->up) x = r.number(a, -1e6, 1e6);
        o->has_up = true;
    }
    else if (a == "--index-orbit") o->index_orbit = true;
    else if (a == "--distance") o->distance = r.number(a, 1e-3, 1e4);
    else if (a == "--fov") o->fov = r.number(a, 0.01, 179);
    else if (a == "--ortho") o->ortho = true;
    else if (a == "--pan") {
        o->pan[0] = r.number(a, -1e3, 1e3);
        o->pan[1] = r.number(a, -1e3, 1e3);
    }
    else if (a == "--size") {
        const auto wh = parse_list(r.value(a), 'x', 2, a, 1, HSO_MAX_IMAGE_DIM);
        o->width = uint32_t(wh[0]);
        o->height = uint32_t(wh[1]);
        if (o->width != wh[0] || o->height != wh[1]) throw UsageError("--size takes whole numbers");
    } else if (a == "-o" || a == "--output") o->output = r.value(a);
    else if (a == "--background") {
        const auto c = parse_list(r.value(a), ',', 4, a, 0, 1);
        for (int i = 0; i < 4; ++i) o->background[i] = float(c[size_t(i)]);
    } else if (a == "--step") o->step = float(r.number(a, 1.0 / 1024, 64));
    else if (a == "--termination") {
        o->termination = float(r.number(a, 1e-6, 1));
        o->has_termination = true;
    } else if (a == "--cut") o->cut = pick<const char *>(a, r.value(a), {{"voxels", "voxels"}, {"work", "work"}});
    else if (a == "--temp-dir") o->temp_dir = r.value(a);
    else if (a == "--shade") o->shade = true;
    else if (a == "--no-jitter") o->jitter = false;
    else if (a == "--clip") {
        if (o->clip_planes.size() == HSO_MAX_CLIP_PLANES)
            throw UsageError("--clip: at most " + std::to_string(HSO_MAX_CLIP_PLANES) + " planes");
        std::array<float, 4> p{};
        for (float &x : p) x = float(r.number(a, -1e30, 1e30));
        if (p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f) throw UsageError("--clip: the normal NX NY NZ is zero");
        o->clip_planes.push_back(p);
    } else if (a == "--crop") {
        o->crop = true;
        for (uint32_t &x : o->crop_box) x = r.integer(a, 0, HSO_MAX_DIM - 1);
        for (int axis = 0; axis < 3; ++axis)
            if (o->crop_box[2 * axis] > o->crop_box[2 * axis + 1])
                throw UsageError(std::string("--crop: the first ") + "xyz"[axis] + " voxel " +
                                 std::to_string(o->crop_box[2 * axis]) + " is after the last " +
                                 std::to_string(o->crop_box[2 * axis + 1]));
    }
    else if (a == "--accel")
        o->accel = pick<hso_accelerator>(a, r.value(a), {{"none", HSO_ACCEL_NONE}, {"octree", HSO_ACCEL_OCTREE},
                                                         {"half-skewed", HSO_ACCEL_HALF_SKEWED},
                                                         {"distance-map", HSO_ACCEL_DISTANCE_MAP}});
    else if (a == "--leap")
        o->leap = pick<hso_leap>(a, r.value(a), {{"template", HSO_LEAP_TEMPLATE}, {"exact", HSO_LEAP_EXACT}});
    else if (a == "--resume")
        o->resume = pick<hso_resume>(a, r.value(a), {{"top", HSO_RESUME_TOP}, {"stay", HSO_RESUME_STAY},
                                                     {"up-one", HSO_RESUME_UP_ONE}, {"climb", HSO_RESUME_CLIMB},
                                                     {"highest", HSO_RESUME_HIGHEST}});
    else if (a == "--levels") o->levels = r.integer(a, 1, HSO_MAX_OCTREE_LEVELS);
    else if (a == "--threads") o->threads = r.integer(a, 1, HSO_MAX_WORKERS);
    else if (a == "--simd") o->simd = parse_simd(a, r.value(a));
    else if (a == "--max-samples") {
        const double n = r.number(a, 0, 1e18);
        if (n != std::floor(n)) throw UsageError("--max-samples takes a whole number");
        o->max_samples = uint64_t(n);
    }
    else if (a == "--frames") o->frames = r.integer(a, 1, 10000);
    else if (a == "--json") o->json = true;
    else if (a == "--quiet") o->quiet = true;
    else if (!a.empty() && a[0] == '-') return false;
    else if (o->volume_path.empty()) o->volume_path = a;
    else throw UsageError("more than one volume given: '" + o->volume_path + "' and '" + a + "'");
    return true;
}

void finish_render_options(RenderOptions *o) {
    if (o->volume_path.empty()) throw UsageError("no volume given (see --help)");
    if (o->has_window != o->has_level)
        throw UsageError(o->has_window ? "--window W needs --level L (the window's centre)"
                                       : "--level L needs --window W (the window's width)");
    check_transfer_choice(transfer_choice(*o, HSO_MODE_COMPOSITE));
    if (o->index_orbit && (!o->view.empty() || o->has_up))
        throw UsageError("--index-orbit is the orbit of earlier versions; it takes no --view or --up");
    if (!o->view.empty() && !o->has_elevation) o->elevation = 0.0;  // the view itself, not 20 degrees above it
    if (o->has_up) orbit_base(o->view, o->up);  // an up along the view is refused before the volume is read
}

TransferChoice transfer_choice(const RenderOptions &o, hso_mode mode) {
    TransferChoice c;
    c.tf = o.tf;
    c.opaque = o.opaque;
    c.colormap = o.colormap;
    c.has_window = o.has_window;
    c.window = o.window;
    c.level = o.level;
    c.mode = mode;
    return c;
}

OrbitBase scene_orbit_base(const VolumeFile &volume, const std::string &view, const double *up) {
    const DatasetInfo *known = find_dataset(volume.name);
    if (!view.empty() || up || !known || volume.orientation.given) return orbit_base(view, up);
    OrbitBase base;
    for (int a = 0; a < 3; ++a) base.eye[a] = known->eye[a], base.up[a] = known->up[a];
    return base;
}

hso_camera render_camera(const RenderOptions &o, const VolumeFile &volume, double azimuth) {
    const DatasetInfo *known = find_dataset(volume.name);
    hso_camera c = o.index_orbit ? orbit_camera(volume, azimuth, o.elevation, o.distance, o.fov, o.ortho,
                                                known ? known->up_sign : 1.0f)
                                 : orbit_camera(volume, azimuth, o.elevation, o.distance, o.fov, o.ortho, 1.0f,
                                                scene_orbit_base(volume, o.view, o.has_up ? o.up : nullptr));
    pan_camera(&c, volume, o.pan[0], o.pan[1]);
    return c;
}

std::string view_note(const RenderOptions &o, const VolumeFile &volume) {
    if (o.view.empty() || volume.orientation.given) return "";
    return "--view " + o.view + ": " + volume.path + " gives no orientation, so its index axes are taken as "
           "patient LPS (x towards the patient's left, y towards the back, z towards the head)";
}

hso_render_desc render_desc(const RenderOptions &o, const hso_camera &camera) {
    hso_render_desc rd{};
    rd.camera = camera;
    rd.step = o.step;
    rd.termination_opacity = o.termination;
    std::memcpy(rd.background, o.background, sizeof rd.background);
    rd.shading = o.shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    rd.accelerator = o.accel;
    rd.leap = o.leap;
    rd.resume = o.resume;
    rd.jitter = o.jitter ? 1 : 0;
    rd.max_samples = o.max_samples;
    rd.clip_plane_count = uint32_t(o.clip_planes.size());
    for (size_t i = 0; i < o.clip_planes.size(); ++i)
        std::memcpy(rd.clip_planes[i], o.clip_planes[i].data(), sizeof rd.clip_planes[i]);
    rd.crop = o.crop ? 1 : 0;
    std::memcpy(rd.crop_box, o.crop_box, sizeof rd.crop_box);
    return rd;
}

std::string degenerate_camera_cause(const VolumeFile &volume) {
    if (!volume.orientation.given) return "";
    double centre[3], diagonal = 0;
    world_centre(volume, centre, &diagonal);
    char where[160];
    std::snprintf(where, sizeof where, "(%g, %g, %g) mm, %.3g box diagonals from the world origin", centre[0],
                  centre[1], centre[2], std::sqrt(centre[0] * centre[0] + centre[1] * centre[1] + centre[2] * centre[2]) /
                      (diagonal > 0 ? diagonal : 1));
    return volume.path + ": its " + volume.orientation.source + " puts the volume's centre at " + where +
           ", too far for a float camera to be held apart from its target (the origin or direction in the file "
           "is wrong, or needs moving near 0)";
}

void check_render(hso_status s, uint64_t max_samples, const VolumeFile &volume) {
    if (s == HSO_ERROR_WORK_LIMIT)
        throw ToolError("render: the frame needs more than " + std::to_string(max_samples) +
                        " samples (--max-samples N raises the limit; 0 removes it)");
    if (s == HSO_ERROR_INVALID_CAMERA) {
        const std::string cause = degenerate_camera_cause(volume);
        if (!cause.empty()) throw ToolError("render: degenerate camera: " + cause);
    }
    check(s, "render");
}

const char *accel_name(hso_accelerator a) {
    switch (a) {
        case HSO_ACCEL_NONE: return "none";
        case HSO_ACCEL_OCTREE: return "octree";
        case HSO_ACCEL_DISTANCE_MAP: return "distance-map";
        case HSO_ACCEL_HALF_SKEWED: return "half-skewed";
        default: return "default";
    }
}

const char *resume_name(hso_resume r) {
    switch (r) {
        case HSO_RESUME_TOP: return "top";
        case HSO_RESUME_STAY: return "stay";
        case HSO_RESUME_UP_ONE: return "up-one";
        case HSO_RESUME_CLIMB: return "climb";
        case HSO_RESUME_HIGHEST: return "highest";
        default: return "default";
    }
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace hso_tools
