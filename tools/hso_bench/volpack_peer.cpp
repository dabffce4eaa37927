// hso-volpack-peer: hso-bench's VolPack peer. Renders one hso scene with VolPack (Lacroute's
// shear-warp, libvolpack1-dev) and reports its classification and render times. hso-bench runs
// it as a child process so that hso-bench itself does not link VolPack:
//
//     hso-volpack-peer SCENE OUT_DIR
//
// SCENE (written by hso-bench, volpack_driver.cpp) holds the volume, hso's transfer-function
// table, hso's orthographic camera, the image size, the termination opacity and how many
// classifications and frames to time. The driver builds VolPack's min-max octree (once per
// volume), classifies the volume `classifications` times (what every transfer-function change
// costs), renders `warmup` untimed and `frames` timed frames, writes the last one to
// OUT_DIR/image.rgba8 (VolPack's own 8-bit premultiplied RGBA, row 0 = hso's top row) and prints
// one JSON object with the times in milliseconds.
//
// The scene is hso's, translated into VolPack's terms:
// - Geometry. VolPack has no voxel spacing and no camera: it maps voxel indices through its
//   matrices to image coordinates. The model matrix is set so that the whole chain
//   (viewport x projection x view x model x VolPack's unit-cube prematrix, projection and view
//   the identity) is hso's orthographic projection of voxel (i, j, k) at (i, j, k) * spacing.
//   VolPack's output pixel x samples image coordinate x, where hso's pixel x is the ray through
//   x + 0.5 of the image plane, so the map carries hso's half-pixel offset. VolPack composites
//   front to back towards decreasing image depth (the reverse of what its manual's "the viewer
//   looks down -z" suggests), so the depth the map gives is minus hso's distance along the view.
// - Colour and opacity. Pre-classified: each voxel value v gets hso's table entry at v (the
//   table interpolated as the engine does), colour x 255 in VolPack's lookup shader (no
//   lighting) and opacity in its classifier table. VolPack corrects opacity for the ray's path
//   through one slice in voxel-index units; hso's is per reference voxel (the smallest spacing)
//   of world distance, so for anisotropic data the opacity given is raised to the exponent that
//   turns one into the other for this view (1 for isotropic data). VolPack stores each voxel's
//   opacity in 8 bits by truncation, which would lose every voxel under 1/255; half a quantum is
//   added to every non-zero entry so that it rounds instead, and voxels that round to 0 are
//   discarded (VP_MIN_VOXEL_OPACITY), which changes no pixel.
// - Early ray termination at hso's termination opacity (VP_MAX_RAY_OPACITY).
#include <volpack.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/core/json_writer.h"
#include "common/core/tool_error.h"
#include "common/zlib/volume_file.h"

using hso_tools::ToolError;

namespace {

struct Scene {
    std::string volume_path;
    uint32_t dims[3] = {0, 0, 0};
    hso_voxel_type type = HSO_VOXEL_UINT8;
    double spacing[3] = {1, 1, 1};
    uint32_t width = 0, height = 0;
    double position[3] = {0, 0, 0}, target[3] = {0, 0, 0}, up[3] = {0, 0, 0};
    double view_height = 0;
    double termination = 0.99;
    uint32_t warmup = 1, frames = 3, classifications = 1;
    std::vector<float> table;   // hso's: entries x (r, g, b, alpha per reference voxel)
    double table_lo = 0, table_hi = 1;
};

// One "key values..." line per setting, "table N LO HI" followed by N lines of r g b a.
Scene read_scene(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw ToolError("cannot open the scene " + path);
    Scene s;
    std::string line;
    bool has_table = false, has_volume = false;
    auto fail = [&](const std::string &what) { throw ToolError(path + ": " + what + " in \"" + line + "\""); };
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string key;
        if (!(f >> key) || key[0] == '#') continue;
        auto numbers = [&](double *out, int n) {
            for (int i = 0; i < n; ++i)
                if (!(f >> out[i]) || !std::isfinite(out[i])) fail("a bad number");
        };
        auto count = [&](uint32_t *out, int n, double lo, double hi) {
            double v[3];
            numbers(v, n);
            for (int i = 0; i < n; ++i) {
                if (!(v[i] >= lo && v[i] <= hi) || v[i] != std::floor(v[i])) fail("a count out of range");
                out[i] = uint32_t(v[i]);
            }
        };
        if (key == "volume") {
            std::getline(f >> std::ws, s.volume_path);
            has_volume = !s.volume_path.empty();
        } else if (key == "dims") count(s.dims, 3, 1, VP_MAX_VOLUME_DIM);
        else if (key == "type") {
            std::string t;
            f >> t;
            if (t == "uint8") s.type = HSO_VOXEL_UINT8;
            else if (t == "uint16") s.type = HSO_VOXEL_UINT16;
            else fail("a voxel type VolPack's driver does not take (uint8, uint16)");
        } else if (key == "spacing") numbers(s.spacing, 3);
        else if (key == "image") {
            uint32_t wh[2];
            count(wh, 2, 1, 8192);
            s.width = wh[0], s.height = wh[1];
        } else if (key == "position") numbers(s.position, 3);
        else if (key == "target") numbers(s.target, 3);
        else if (key == "up") numbers(s.up, 3);
        else if (key == "view_height") numbers(&s.view_height, 1);
        else if (key == "termination") numbers(&s.termination, 1);
        else if (key == "frames") {
            uint32_t wf[2];
            count(wf, 2, 0, 10000);
            s.warmup = wf[0], s.frames = wf[1];
        } else if (key == "classifications") count(&s.classifications, 1, 1, 1000);
        else if (key == "table") {
            uint32_t n;
            count(&n, 1, 1, 1u << 20);
            double lohi[2];
            numbers(lohi, 2);
            s.table_lo = lohi[0], s.table_hi = lohi[1];
            s.table.resize(size_t(n) * 4);
            for (float &x : s.table) {
                double v;
                if (!(in >> v) || !(v >= 0.0 && v <= 1.0)) throw ToolError(path + ": a table entry outside [0, 1]");
                x = float(v);
            }
            std::getline(in, line);
            has_table = true;
        } else fail("an unknown key");
    }
    if (!has_volume || !has_table || s.width == 0 || s.dims[0] == 0)
        throw ToolError(path + ": the scene needs volume, dims, image and table");
    if (!(s.table_hi > s.table_lo)) throw ToolError(path + ": the table's window is empty");
    if (s.frames == 0) throw ToolError(path + ": frames: at least one timed frame");
    for (double sp : s.spacing)
        if (!(sp > 0.0)) throw ToolError(path + ": spacing must be positive");
    if (!(s.termination > 0.0 && s.termination <= 1.0)) throw ToolError(path + ": termination must be in (0, 1]");
    return s;
}

struct V3 {
    double x, y, z;
};
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 unit(V3 a) {
    const double l = std::sqrt(dot(a, a));
    if (!(l > 0.0)) throw ToolError("the camera is degenerate (position = target, or up along the view)");
    return {a.x / l, a.y / l, a.z / l};
}
V3 v3(const double *p) { return {p[0], p[1], p[2]}; }

// hso's orthographic camera frame (engine: resolve_camera): right = forward x up, up made
// perpendicular; the view height 0 means the diagonal of the box [-0.5, dims - 0.5] * spacing.
struct Frame {
    V3 eye, forward, right, up;
    double half_width, half_height;
};

Frame camera_frame(const Scene &s) {
    Frame c;
    c.eye = v3(s.position);
    c.forward = unit(sub(v3(s.target), c.eye));
    c.right = unit(cross(c.forward, v3(s.up)));
    c.up = cross(c.right, c.forward);
    double diagonal2 = 0;
    for (int a = 0; a < 3; ++a) diagonal2 += double(s.dims[a]) * s.spacing[a] * double(s.dims[a]) * s.spacing[a];
    c.half_height = 0.5 * (s.view_height > 0.0 ? s.view_height : std::sqrt(diagonal2));
    c.half_width = c.half_height * double(s.width) / double(s.height);
    return c;
}

void multiply(const double a[4][4], const double b[4][4], double out[4][4]) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            double v = 0;
            for (int k = 0; k < 4; ++k) v += a[r][k] * b[k][c];
            out[r][c] = v;
        }
}

// VolPack's model matrix for hso's view. VolPack's chain is viewport * project * view * model *
// prematrix (vp_view.c: VPComputeViewTransform); with project = view = identity, model =
// viewport^-1 * target * prematrix^-1, where `target` takes voxel indices to VolPack image
// coordinates (x, y in pixels, depth).
void model_matrix(const Scene &s, const Frame &c, double model[4][4]) {
    const double W = s.width, H = s.height;
    const double px = 0.5 * W / c.half_width, py = 0.5 * H / c.half_height;   // pixels per world unit
    double target[4][4] = {};
    const V3 axes[3] = {c.right, c.up, c.forward};
    // hso's pixel of a point: x = (sx / half_width + 1) W / 2 - 0.5 for its ray through x + 0.5
    // (the engine's ScreenProjection::to_pixel), y likewise from the top; VolPack's pixel x is
    // at x, so these are VolPack's coordinates as they are. Depth: minus the distance along the
    // view, in pixels (VolPack composites from high depth to low).
    const double scale[3] = {px, -py, -py};
    const double offset[3] = {0.5 * W - 0.5, 0.5 * H - 0.5, 0.0};
    for (int r = 0; r < 3; ++r) {
        const V3 a = axes[r];
        const double along[3] = {a.x, a.y, a.z};
        for (int k = 0; k < 3; ++k) target[r][k] = scale[r] * along[k] * s.spacing[k];
        target[r][3] = offset[r] - scale[r] * dot(a, c.eye);
    }
    target[3][3] = 1;

    // vp_view.c: viewport x' = W/2 (x + 1), y' = H/2 (y + 1), z' = (1 - z) / 2.
    const double viewport_inverse[4][4] = {
        {2.0 / W, 0, 0, -1}, {0, 2.0 / H, 0, -1}, {0, 0, -2, 1}, {0, 0, 0, 1}};
    // vp_view.c: prematrix o = (index - dims / 2) / max dim, so index = o * max dim + dims / 2.
    const double maxdim = std::max({s.dims[0], s.dims[1], s.dims[2]});
    const double prematrix_inverse[4][4] = {{maxdim, 0, 0, 0.5 * s.dims[0]},
                                            {0, maxdim, 0, 0.5 * s.dims[1]},
                                            {0, 0, maxdim, 0.5 * s.dims[2]},
                                            {0, 0, 0, 1}};
    double t[4][4];
    multiply(target, prematrix_inverse, t);
    multiply(viewport_inverse, t, model);
}

// VolPack raises a voxel's opacity to the power of the ray's length through one slice in index
// units; hso to the power of that length in world units over the smallest spacing. Both scale
// with the slice, so their ratio is 1 / (smallest spacing * |forward in index units per world
// unit|), the same for every principal axis.
double opacity_exponent(const Scene &s, const Frame &c) {
    const double f[3] = {c.forward.x, c.forward.y, c.forward.z};
    double n2 = 0;
    for (int a = 0; a < 3; ++a) n2 += (f[a] / s.spacing[a]) * (f[a] / s.spacing[a]);
    const double smallest = std::min({s.spacing[0], s.spacing[1], s.spacing[2]});
    return 1.0 / (smallest * std::sqrt(n2));
}

// hso's table at scalar v: position (v - lo) / (hi - lo) * (entries - 1), clamped, entries
// interpolated linearly (hso.h, hso_transfer_function_desc).
void table_at(const Scene &s, double v, float rgba[4]) {
    const size_t n = s.table.size() / 4;
    double pos = (v - s.table_lo) / (s.table_hi - s.table_lo) * double(n - 1);
    pos = std::clamp(pos, 0.0, double(n - 1));
    const size_t i = std::min(size_t(pos), n - 1), j = std::min(i + 1, n - 1);
    const double t = pos - double(i);
    for (int c = 0; c < 4; ++c) rgba[c] = float(s.table[i * 4 + c] + t * (s.table[j * 4 + c] - s.table[i * 4 + c]));
}

void vp_check(vpResult r, const char *what) {
    if (r != VP_OK)
        throw ToolError(std::string("VolPack: ") + what + ": " + vpGetErrorString(r));
}

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int run(int argc, char **argv) {
    if (argc != 3) throw hso_tools::UsageError("usage: hso-volpack-peer SCENE OUT_DIR");
    const Scene s = read_scene(argv[1]);
    const std::string out_dir = argv[2];

    hso_tools::VolumeOverrides o;
    o.has_dims = o.has_type = o.has_spacing = true;
    for (int a = 0; a < 3; ++a) o.dims[a] = s.dims[a], o.spacing[a] = float(s.spacing[a]);
    o.type = s.type;
    const hso_tools::VolumeFile v = hso_tools::load_volume(s.volume_path, o);
    const size_t count = size_t(v.voxel_count());
    // VolPack takes the voxel array's size as an int.
    if (count > size_t(INT32_MAX) / sizeof(uint16_t)) throw ToolError(s.volume_path + ": too large for VolPack");
    // The lookup shader's colour index must be a 2-byte field (vp_check.c), so every voxel is
    // one uint16 that both the shader and the classifier index.
    std::vector<uint16_t> voxels(count);
    if (v.type == HSO_VOXEL_UINT8) {
        const auto *p = static_cast<const uint8_t *>(v.voxels());
        std::copy(p, p + count, voxels.begin());
    } else if (v.type == HSO_VOXEL_UINT16) {
        const auto *p = static_cast<const uint16_t *>(v.voxels());
        std::copy(p, p + count, voxels.begin());
    } else {
        throw ToolError(s.volume_path + ": VolPack's driver takes uint8 and uint16 volumes");
    }
    const uint32_t max_value = *std::max_element(voxels.begin(), voxels.end());

    const Frame camera = camera_frame(s);
    const double exponent = opacity_exponent(s, camera);
    constexpr double kQuantum = 1.0 / VP_OPACITY_MAX;
    std::vector<float> opacity(max_value + 1), colour(size_t(max_value + 1) * 3);
    for (uint32_t value = 0; value <= max_value; ++value) {
        float rgba[4];
        table_at(s, value, rgba);
        const double a = 1.0 - std::pow(1.0 - double(rgba[3]), exponent);
        opacity[value] = a > 0.0 ? float(std::min(1.0, a + 0.5 * kQuantum)) : 0.0f;
        for (int c = 0; c < 3; ++c) colour[size_t(value) * 3 + c] = 255.0f * rgba[c];
    }

    vpContext *vpc = vpCreateContext();
    if (!vpc) throw ToolError("VolPack: cannot create a context");
    struct Destroy {
        vpContext *c;
        ~Destroy() { vpDestroyContext(c); }
    } destroy{vpc};
    const int stride = int(sizeof(uint16_t));
    vp_check(vpSetVolumeSize(vpc, int(s.dims[0]), int(s.dims[1]), int(s.dims[2])), "volume size");
    vp_check(vpSetVoxelSize(vpc, stride, 1, 1, 1), "voxel size");
    vp_check(vpSetVoxelField(vpc, 0, stride, 0, int(max_value)), "voxel field");
    vp_check(vpSetRawVoxels(vpc, voxels.data(), int(count * sizeof(uint16_t)), stride, stride * int(s.dims[0]),
                                 stride * int(s.dims[0] * s.dims[1])),
             "raw voxels");
    vp_check(vpSetClassifierTable(vpc, 0, 0, opacity.data(), int(opacity.size() * sizeof(float))), "classifier");
    vp_check(vpSetLookupShader(vpc, 3, 1, 0, colour.data(), int(colour.size() * sizeof(float)), 0, nullptr, 0),
             "shader");
    vp_check(vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 0.999 * kQuantum), "minimum voxel opacity");
    vp_check(vpSetd(vpc, VP_MAX_RAY_OPACITY, s.termination), "maximum ray opacity");

    // The min-max octree speeds up every later classification (VolPack's manual advises it when
    // one volume is classified with several transfer functions). Nodes of 4 voxels, split where
    // they span more than 1/64 of the values (4 for 8-bit data, as VolPack's example).
    auto t0 = std::chrono::steady_clock::now();
    vp_check(vpMinMaxOctreeThreshold(vpc, 0, std::max(1, int(max_value + 1) / 64)), "octree threshold");
    vp_check(vpCreateMinMaxOctree(vpc, 0, 4), "octree");
    const double octree_ms = ms_since(t0);
    std::vector<double> classify_ms;
    for (uint32_t i = 0; i < s.classifications; ++i) {
        t0 = std::chrono::steady_clock::now();
        vp_check(vpClassifyVolume(vpc), "classification");
        classify_ms.push_back(ms_since(t0));
    }
    int classified_bytes = 0;
    for (int option : {VP_VIEW_X_SIZE, VP_VIEW_Y_SIZE, VP_VIEW_Z_SIZE}) {
        int bytes = 0;
        vp_check(vpGeti(vpc, option, &bytes), "classified size");
        classified_bytes += bytes;
    }

    double model[4][4];
    model_matrix(s, camera, model);
    vp_check(vpCurrentMatrix(vpc, VP_PROJECT), "projection matrix");
    vp_check(vpIdentityMatrix(vpc), "projection matrix");
    vp_check(vpCurrentMatrix(vpc, VP_VIEW), "view matrix");
    vp_check(vpIdentityMatrix(vpc), "view matrix");
    vp_check(vpCurrentMatrix(vpc, VP_MODEL), "model matrix");
    vp_check(vpSetMatrix(vpc, model), "model matrix");
    std::vector<unsigned char> image(size_t(s.width) * s.height * 4);
    vp_check(vpSetImage(vpc, image.data(), int(s.width), int(s.height), int(s.width * 4), VP_RGBA), "image");

    std::vector<double> render_ms;
    for (uint32_t f = 0; f < s.warmup + s.frames; ++f) {
        t0 = std::chrono::steady_clock::now();
        vp_check(vpRenderClassifiedVolume(vpc), "render");
        if (f >= s.warmup) render_ms.push_back(ms_since(t0));
    }
    int axis = 0;
    vp_check(vpGeti(vpc, VP_VIEW_AXIS, &axis), "view axis");

    const std::string image_path = out_dir + "/image.rgba8";
    {
        std::ofstream f(image_path, std::ios::binary);
        f.write(reinterpret_cast<const char *>(image.data()), std::streamsize(image.size()));
        if (!f) throw ToolError("cannot write " + image_path);
    }
    hso_tools::JsonWriter j;
    j.begin_object();
    j.value("volpack_version", VP_VERSION);
    j.value("principal_axis", std::string(1, "xyz"[axis >= 0 && axis < 3 ? axis : 0]));
    j.value("opacity_exponent", exponent);
    j.value("voxel_max", uint64_t(max_value));
    j.value("classified_bytes", uint64_t(classified_bytes));
    j.value("octree_ms", octree_ms);
    j.begin_array("classify_ms");
    for (double t : classify_ms) j.value(nullptr, t);
    j.end_array();
    j.begin_array("render_ms");
    for (double t : render_ms) j.value(nullptr, t);
    j.end_array();
    j.end_object();
    std::printf("%s\n", j.str().c_str());
    return 0;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-volpack-peer", run, argc, argv); }
