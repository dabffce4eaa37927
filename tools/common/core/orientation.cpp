#include "common/core/orientation.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/core/volume.h"

namespace hso_tools {
namespace {

double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// a -= (a . u) u for a unit u; then a is scaled to unit length. False if nothing is left of it.
bool orthonormalise(double a[3], const double *const *units, int count) {
    for (int i = 0; i < count; ++i) {
        const double d = dot(a, units[i]);
        for (int r = 0; r < 3; ++r) a[r] -= d * units[i][r];
    }
    const double n = std::sqrt(dot(a, a));
    if (!(n > 1e-6) || !std::isfinite(n)) return false;
    for (int r = 0; r < 3; ++r) a[r] /= n;
    return true;
}

std::string vector_text(const double v[3]) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v[0], v[1], v[2]);
    return buf;
}

}  // namespace

Orientation make_orientation(const double axes[3][3], const double origin[3], const std::string &source,
                             std::vector<std::string> *notes) {
    Orientation o;
    double unit[3][3];
    bool finite = std::isfinite(origin[0]) && std::isfinite(origin[1]) && std::isfinite(origin[2]);
    for (int a = 0; a < 3; ++a)
        for (int r = 0; r < 3; ++r) {
            unit[a][r] = axes[a][r];
            finite = finite && std::isfinite(axes[a][r]);
        }
    const double *first[1] = {unit[0]}, *first_two[2] = {unit[0], unit[1]};
    if (!finite || !orthonormalise(unit[0], nullptr, 0)) {
        notes->push_back(source + " is unusable (a zero or non-finite axis or origin); the volume is drawn in index order");
        return o;
    }
    // The angle the file's axes are off a right angle, before they are made perpendicular.
    double worst = 0.0;
    double copy[3][3];
    std::memcpy(copy, axes, sizeof copy);
    for (int a = 0; a < 3; ++a) {
        const double n = std::sqrt(dot(copy[a], copy[a]));
        for (int r = 0; r < 3 && n > 0.0; ++r) copy[a][r] /= n;
    }
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) worst = std::fmax(worst, std::fabs(dot(copy[a], copy[b])));
    if (!orthonormalise(unit[1], first, 1) || !orthonormalise(unit[2], first_two, 2)) {
        notes->push_back(source + " has parallel axes; the volume is drawn in index order");
        return o;
    }
    if (worst > 1e-4) {
        char buf[160];
        std::snprintf(buf, sizeof buf, " has axes %.3g degrees off a right angle (a sheared grid); drawn unsheared",
                      std::asin(std::fmin(worst, 1.0)) * 180.0 / 3.14159265358979323846);
        notes->push_back(source + buf);
    }
    o.given = true;
    o.source = source;
    for (int r = 0; r < 3; ++r) {
        o.origin[r] = origin[r];
        for (int a = 0; a < 3; ++a) o.direction[r][a] = unit[a][r] + 0.0;  // + 0: no -0 in reports
    }
    return o;
}

std::string axis_codes(const Orientation &o) {
    static const char plus[3] = {'L', 'P', 'S'}, minus[3] = {'R', 'A', 'I'};
    std::string codes;
    for (int a = 0; a < 3; ++a) {
        int best = 0;
        for (int r = 1; r < 3; ++r)
            if (std::fabs(o.direction[r][a]) > std::fabs(o.direction[best][a])) best = r;
        codes += o.direction[best][a] >= 0.0 ? plus[best] : minus[best];
    }
    return codes;
}

std::string orientation_text(const Orientation &o) {
    if (!o.given) return "none in the file: index axes taken as patient L, P, S, origin 0";
    const double axis[3][3] = {{o.direction[0][0], o.direction[1][0], o.direction[2][0]},
                               {o.direction[0][1], o.direction[1][1], o.direction[2][1]},
                               {o.direction[0][2], o.direction[1][2], o.direction[2][2]}};
    return "from the " + o.source + " (patient LPS): index axes point " + axis_codes(o) + ", x along " +
           vector_text(axis[0]) + ", y along " + vector_text(axis[1]) + ", z along " + vector_text(axis[2]) +
           ", voxel 0 at " + vector_text(o.origin);
}

void world_centre(const VolumeFile &v, double centre[3], double *diagonal) {
    double local[3], diag2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double lo = -0.5 * v.spacing[a], hi = (v.dims[a] - 0.5) * v.spacing[a];
        local[a] = 0.5 * (lo + hi);
        diag2 += (hi - lo) * (hi - lo);
    }
    *diagonal = std::sqrt(diag2);
    if (!v.orientation.given) {  // the plain volume frame, bit for bit as before orientation
        for (int a = 0; a < 3; ++a) centre[a] = local[a];
        return;
    }
    for (int r = 0; r < 3; ++r) centre[r] = v.orientation.origin[r] + dot(v.orientation.direction[r], local);
}

bool anatomical_view(const std::string &name, double toward_eye[3], double up[3]) {
    struct View {
        const char *name;
        double eye[3], up[3];
    };
    // LPS: the eye on the named side; heads up in the side views, anterior up from above and
    // below (the inferior view is the radiological axial view: patient left on the image right).
    static const View views[] = {{"anterior", {0, -1, 0}, {0, 0, 1}}, {"posterior", {0, 1, 0}, {0, 0, 1}},
                                 {"left", {1, 0, 0}, {0, 0, 1}},      {"right", {-1, 0, 0}, {0, 0, 1}},
                                 {"superior", {0, 0, 1}, {0, -1, 0}}, {"inferior", {0, 0, -1}, {0, -1, 0}}};
    for (const View &v : views)
        if (name == v.name) {
            std::memcpy(toward_eye, v.eye, sizeof v.eye);
            std::memcpy(up, v.up, sizeof v.up);
            return true;
        }
    return false;
}

}  // namespace hso_tools
