// libhso_io: the C face of the tools' readers, presets and camera (tools/include/hso/hso_io.h).
// Every entry point calls the same hso_tools function the command-line tools call, so the two
// cannot drift apart, and catches what it throws: no exception crosses the C boundary.
#include "hso/hso_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "common/core/dicom_child.h"
#include "common/core/engine_session.h"
#include "common/core/progress.h"
#include "common/core/render_options.h"
#include "common/core/scene_transfer_function.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/brick_render.h"
#include "common/zlib/volume_file.h"
#include "common/zlib/volume_formats.h"

using namespace hso_tools;

namespace {

// What a public struct's `internal` points at: the C++ objects its pointers refer to.
struct VolumeHolder {
    VolumeFile file;
    std::vector<const char *> notes;
};

struct TableHolder {
    TransferTable table;
    std::vector<std::string> notes;
    std::vector<const char *> note_pointers;
};

// The public face of a baked table and its notes, which it points into.
hso_io_transfer_table *public_table(std::unique_ptr<TableHolder> holder) {
    for (const std::string &note : holder->notes) holder->note_pointers.push_back(note.c_str());
    auto table = std::make_unique<hso_io_transfer_table>();
    table->desc = holder->table.desc();
    table->note_count = uint32_t(holder->note_pointers.size());
    table->notes = holder->note_pointers.data();
    table->internal = holder.release();
    return table.release();
}

void set_error(char *error, size_t error_size, const char *message) {
    if (!error || error_size == 0) return;
    const size_t n = std::min(std::strlen(message), error_size - 1);
    std::memcpy(error, message, n);
    error[n] = '\0';
}

// Runs body, turning what the tools throw into a status and the message they would print.
template <class Body>
hso_io_status guarded(char *error, size_t error_size, Body body) {
    set_error(error, error_size, "");
    try {
        body();
        return HSO_IO_OK;
    } catch (const ToolError &e) {
        set_error(error, error_size, e.what());
        return e.exit_code == 2 ? HSO_IO_ERROR_INVALID_ARGUMENT : HSO_IO_ERROR_INPUT;
    } catch (const std::bad_alloc &) {
        set_error(error, error_size, "out of memory");
        return HSO_IO_ERROR_OUT_OF_MEMORY;
    } catch (const std::exception &e) {
        set_error(error, error_size, e.what());
        return HSO_IO_ERROR_INPUT;
    } catch (...) {
        set_error(error, error_size, "unknown error");
        return HSO_IO_ERROR_INPUT;
    }
}

hso_io_status null_pointer(char *error, size_t error_size, const char *what) {
    set_error(error, error_size, (std::string(what) + " is NULL").c_str());
    return HSO_IO_ERROR_NULL_POINTER;
}

bool is_voxel_type(hso_voxel_type t) {
    return t == HSO_VOXEL_UINT8 || t == HSO_VOXEL_UINT16 || t == HSO_VOXEL_INT16 || t == HSO_VOXEL_FLOAT32;
}

// The C options as the tools' overrides, with the ranges hso-render's --dims and --spacing take.
VolumeOverrides overrides_from(const hso_io_read_options *o) {
    VolumeOverrides v;
    if (!o) return v;
    if (o->dims[0] || o->dims[1] || o->dims[2]) {
        for (int a = 0; a < 3; ++a) {
            if (o->dims[a] < 1 || o->dims[a] > HSO_MAX_DIM)
                throw UsageError("options.dims: each must be in [1, " +
                                 std::to_string(HSO_MAX_DIM) + "]");
            v.dims[a] = o->dims[a];
        }
        v.has_dims = true;
    }
    if (o->type != HSO_VOXEL_DEFAULT) {
        if (!is_voxel_type(o->type))
            throw UsageError("options.type: not a voxel type (uint8, uint16, int16 or float32)");
        v.type = o->type;
        v.has_type = true;
    }
    if (o->spacing[0] != 0 || o->spacing[1] != 0 || o->spacing[2] != 0) {
        for (int a = 0; a < 3; ++a) {
            if (!(o->spacing[a] >= 1e-6f && o->spacing[a] <= 1e6f))
                throw UsageError("options.spacing: each must be in [1e-06, 1e+06]");
            v.spacing[a] = o->spacing[a];
        }
        v.has_spacing = true;
    }
    if (o->series) v.series = o->series;
    return v;
}

// Throws UsageError "what: VALUE is outside [LO, HI]" (NaN included), numbers as %g prints them.
void check_range(double value, double lo, double hi, const char *what) {
    if (value >= lo && value <= hi) return;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: %g is outside [%g, %g]", what, value, lo, hi);
    throw UsageError(buf);
}

// The public struct over a volume the holder keeps (voxels NULL when it holds none).
hso_io_volume *new_volume(std::unique_ptr<VolumeHolder> holder) {
    auto volume = std::make_unique<hso_io_volume>();
    const VolumeFile &f = holder->file;
    for (const std::string &note : f.notes) holder->notes.push_back(note.c_str());
    volume->path = f.path.c_str();
    volume->name = f.name.c_str();
    volume->format = f.format.c_str();
    volume->type = f.type;
    std::memcpy(volume->dims, f.dims, sizeof volume->dims);
    std::memcpy(volume->spacing, f.spacing, sizeof volume->spacing);
    volume->voxels = f.storage.empty() ? nullptr : f.voxels();
    volume->size_bytes = f.storage.empty() ? 0 : size_t(f.voxel_count()) * f.voxel_bytes();
    volume->note_count = uint32_t(holder->notes.size());
    volume->notes = holder->notes.data();
    for (int r = 0; r < 3; ++r) {
        volume->origin[r] = float(f.orientation.origin[r]);
        for (int c = 0; c < 3; ++c) volume->direction[3 * r + c] = float(f.orientation.direction[r][c]);
    }
    volume->oriented = f.orientation.given ? 1 : 0;
    volume->internal = holder.release();
    return volume.release();
}

}  // namespace

extern "C" {

const char *hso_io_status_string(hso_io_status status) {
    switch (status) {
        case HSO_IO_OK:
            return "ok";
        case HSO_IO_ERROR_NULL_POINTER:
            return "null pointer";
        case HSO_IO_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case HSO_IO_ERROR_INPUT:
            return "bad input file";
        case HSO_IO_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        default:
            return "unknown status";
    }
}

uint32_t hso_io_version(void) {
    return HSO_VERSION;
}

hso_io_status hso_io_read_volume(const char *path, const hso_io_read_options *options,
                                 hso_io_volume **out, char *error, size_t error_size) {
    if (out) *out = nullptr;
    if (!path) return null_pointer(error, error_size, "path");
    if (!out) return null_pointer(error, error_size, "out");
    return guarded(error, error_size, [&] {
        // The slice-stack reader lives with the OpenImageIO code and is switched on through a
        // plain global pointer, as the tools do at start-up; once, so that threads reading
        // volumes at the same time do not race on it.
        static std::once_flag readers_enabled;
        std::call_once(readers_enabled, [] {
            enable_slice_stacks();
#ifdef HSO_IO_DICOM
            set_dicom_loader(load_in_child);  // GDCM in hso-dicom-reader, as the tools run it
#endif
        });
        const VolumeOverrides overrides = overrides_from(options);
        auto holder = std::make_unique<VolumeHolder>();
        holder->file = load_volume(path, overrides);
        *out = new_volume(std::move(holder));
    });
}

hso_io_status hso_io_read_volume_info(const char *path, const hso_io_read_options *options, hso_io_volume **out,
                                      char *error, size_t error_size) {
    if (out) *out = nullptr;
    if (!path) return null_pointer(error, error_size, "path");
    if (!out) return null_pointer(error, error_size, "out");
    return guarded(error, error_size, [&] {
        auto holder = std::make_unique<VolumeHolder>();
        holder->file = read_volume_info(path, overrides_from(options));
        *out = new_volume(std::move(holder));
    });
}

void hso_io_volume_free(hso_io_volume *volume) {
    if (!volume) return;
    delete static_cast<VolumeHolder *>(volume->internal);
    delete volume;
}

hso_io_status hso_io_volume_describe(const hso_io_volume *volume, hso_volume_desc *out) {
    if (out) std::memset(out, 0, sizeof *out);
    if (!volume || !out) return HSO_IO_ERROR_NULL_POINTER;
    out->voxels = volume->voxels;
    out->type = volume->type;
    std::memcpy(out->dims, volume->dims, sizeof out->dims);
    std::memcpy(out->spacing, volume->spacing, sizeof out->spacing);
    std::memcpy(out->direction, volume->direction, sizeof out->direction);
    std::memcpy(out->origin, volume->origin, sizeof out->origin);
    return HSO_IO_OK;
}

uint32_t hso_io_preset_count(void) {
    return uint32_t(presets().size());
}

const char *hso_io_preset_name(uint32_t index) {
    return index < presets().size() ? presets()[index].name : nullptr;
}

const char *hso_io_preset_description(uint32_t index) {
    return index < presets().size() ? presets()[index].description : nullptr;
}

const char *hso_io_preset_suits(uint32_t index) {
    return index < presets().size() ? presets()[index].suits : nullptr;
}

const char *hso_io_default_transfer_function(const hso_io_volume *volume, int opaque) {
    // hso-render's choice when --tf is not given.
    const DatasetInfo *known = volume ? find_dataset(volume->name) : nullptr;
    if (!known) return "ramp";
    return opaque ? known->opaque : known->translucent;
}

hso_io_status hso_io_transfer_function(const char *preset_or_path, double value_lo, double value_hi,
                                       hso_io_transfer_table **out, char *error,
                                       size_t error_size) {
    if (out) *out = nullptr;
    if (!preset_or_path) return null_pointer(error, error_size, "preset_or_path");
    if (!out) return null_pointer(error, error_size, "out");
    return guarded(error, error_size, [&] {
        const std::vector<ControlPoint> points = load_transfer_function(preset_or_path);
        auto holder = std::make_unique<TableHolder>();
        // NaN compares false: no range known, so the table spans the control points.
        holder->table = value_lo <= value_hi ? fit_transfer_function(points, value_lo, value_hi,
                                                                     preset_or_path, &holder->notes)
                                             : bake_transfer_function(points);
        *out = public_table(std::move(holder));
    });
}

hso_io_status hso_io_scene_transfer_function(const hso_io_transfer_request *request, double value_lo,
                                             double value_hi, hso_io_transfer_table **out, char *error,
                                             size_t error_size) {
    if (out) *out = nullptr;
    if (!request) return null_pointer(error, error_size, "request");
    if (!out) return null_pointer(error, error_size, "out");
    return guarded(error, error_size, [&] {
        check_range(value_lo, -3.4e38, 3.4e38, "value_lo");
        check_range(value_hi, value_lo, 3.4e38, "value_hi");
        TransferChoice choice;
        choice.tf = request->tf ? request->tf : "";
        choice.opaque = request->opaque != 0;
        choice.colormap = request->colormap ? request->colormap : "";
        if (request->window != 0 || request->level != 0) {
            check_range(request->window, 1e-30, 1e30, "window");
            check_range(request->level, -1e30, 1e30, "level");
            choice.has_window = true;
            choice.window = request->window;
            choice.level = request->level;
        }
        if (request->mode != HSO_MODE_DEFAULT && request->mode != HSO_MODE_COMPOSITE &&
            request->mode != HSO_MODE_MIP && request->mode != HSO_MODE_MINIP)
            throw UsageError("mode: not an hso_mode");
        choice.mode = request->mode == HSO_MODE_DEFAULT ? HSO_MODE_COMPOSITE : request->mode;
        const SceneTransfer scene(choice, request->dataset_name ? find_dataset(request->dataset_name) : nullptr);
        auto holder = std::make_unique<TableHolder>();
        holder->table = scene.table(value_lo, value_hi, &holder->notes);
        *out = public_table(std::move(holder));
    });
}

void hso_io_transfer_table_free(hso_io_transfer_table *table) {
    if (!table) return;
    delete static_cast<TableHolder *>(table->internal);
    delete table;
}

}  // extern "C"

// (Outside the extern "C" block: these return C++ types.)
namespace {

// The volume shape orbit_camera reads (dims, spacing, orientation), checked as hso-render
// would; and hso-render's option ranges for the camera.
VolumeFile camera_shape(const uint32_t dims[3], const float spacing[3], const float *direction,
                        const float *origin, double azimuth_deg, double elevation_deg, double distance,
                        double fov_deg) {
    VolumeFile shape;
    for (int a = 0; a < 3; ++a) {
        if (dims[a] < 1 || dims[a] > HSO_MAX_DIM)
            throw UsageError("dims: each must be in [1, " + std::to_string(HSO_MAX_DIM) + "]");
        if (!(std::isfinite(spacing[a]) && spacing[a] > 0)) throw UsageError("spacing: each must be finite and > 0");
        shape.dims[a] = dims[a];
        shape.spacing[a] = spacing[a];
    }
    if (direction || origin) {
        double axes[3][3], o[3];
        for (int a = 0; a < 3; ++a) {
            o[a] = origin ? origin[a] : 0.0;
            for (int r = 0; r < 3; ++r) axes[a][r] = direction ? direction[3 * r + a] : double(a == r);
        }
        std::vector<std::string> notes;
        shape.orientation = make_orientation(axes, o, "direction", &notes);
        if (!shape.orientation.given) throw UsageError("direction and origin: not finite, or axes zero or parallel");
    }
    check_range(azimuth_deg, -1e6, 1e6, "azimuth");
    check_range(elevation_deg, -1e6, 1e6, "elevation");
    check_range(distance, 1e-3, 1e4, "distance");
    check_range(fov_deg, 0.01, 179, "fov");
    return shape;
}

}  // namespace

extern "C" {

hso_io_status hso_io_orbit_camera(const uint32_t dims[3], const float spacing[3],
                                  const char *dataset_name, double azimuth_deg,
                                  double elevation_deg, double distance, double fov_deg,
                                  int orthographic, hso_camera *out, char *error,
                                  size_t error_size) {
    return hso_io_view_camera(dims, spacing, nullptr, nullptr, dataset_name, nullptr, nullptr, azimuth_deg,
                              elevation_deg, distance, fov_deg, orthographic, out, error, error_size);
}

hso_io_status hso_io_view_camera(const uint32_t dims[3], const float spacing[3], const float direction[9],
                                 const float origin[3], const char *dataset_name, const char *view,
                                 const float up[3], double azimuth_deg, double elevation_deg, double distance,
                                 double fov_deg, int orthographic, hso_camera *out, char *error,
                                 size_t error_size) {
    if (out) std::memset(out, 0, sizeof *out);
    if (!dims) return null_pointer(error, error_size, "dims");
    if (!spacing) return null_pointer(error, error_size, "spacing");
    if (!out) return null_pointer(error, error_size, "out");
    return guarded(error, error_size, [&] {
        const VolumeFile shape =
            camera_shape(dims, spacing, direction, origin, azimuth_deg, elevation_deg, distance, fov_deg);
        double up_vector[3];
        for (int a = 0; up && a < 3; ++a) {
            check_range(up[a], -1e6, 1e6, "up");
            up_vector[a] = up[a];
        }
        VolumeFile named = shape;  // hso-render's orbit: the dataset's upright one, unless told otherwise
        named.name = dataset_name ? dataset_name : "";
        *out = orbit_camera(shape, azimuth_deg, elevation_deg, distance, fov_deg, orthographic != 0, 1.0f,
                            scene_orbit_base(named, view ? view : "", up ? up_vector : nullptr));
    });
}

hso_io_status hso_io_render_bricks(const char *path, const hso_io_read_options *options,
                                   const char *transfer_function, const hso_render_desc *render,
                                   const hso_io_brick_options *bricks, const hso_image *image,
                                   hso_io_brick_report *report, char *error, size_t error_size) {
    if (report) std::memset(report, 0, sizeof *report);
    if (!path) return null_pointer(error, error_size, "path");
    if (!render) return null_pointer(error, error_size, "render");
    if (!image) return null_pointer(error, error_size, "image");
    if (!image->pixels) return null_pointer(error, error_size, "image->pixels");
    return guarded(error, error_size, [&] {
        const double start = seconds_now();
        const hso_io_brick_options none{};
        const hso_io_brick_options &b = bricks ? *bricks : none;
        if (!b.max_memory && !b.bricks) throw UsageError("bricks: give max_memory, bricks or both");
        if (b.bricks > 65536) throw UsageError("bricks->bricks: at most 65536");
        if (image->format != HSO_FORMAT_RGBA8 && image->format != HSO_FORMAT_RGBA32F)
            throw UsageError("image->format: not HSO_FORMAT_RGBA8 or HSO_FORMAT_RGBA32F");
        if (image->width < 1 || image->height < 1 || image->width > HSO_MAX_IMAGE_DIM || image->height > HSO_MAX_IMAGE_DIM)
            throw UsageError("image: width and height must be in [1, " + std::to_string(HSO_MAX_IMAGE_DIM) + "]");
        const size_t pixel = image->format == HSO_FORMAT_RGBA8 ? 4 : 16;
        const size_t stride = image->row_stride ? image->row_stride : image->width * pixel;
        if (stride < image->width * pixel || stride % 4)
            throw UsageError("image->row_stride: less than a row, or not a multiple of 4");
        BrickSettings settings;
        settings.max_memory = b.max_memory;
        settings.bricks = b.bricks;
        settings.cut_by_work = b.cut_by_work != 0;
        settings.temp_dir = b.temp_dir ? b.temp_dir : "";
        settings.workers = b.worker_count ? b.worker_count : 2;
        settings.simd = b.simd;
        if (b.progress) settings.progress = [&](uint32_t done, uint32_t total) { b.progress(done, total, b.user); };
        BrickRenderer renderer(path, overrides_from(options), settings);
        const VolumeFile &volume = renderer.volume();
        const DatasetInfo *known = find_dataset(volume.name);
        TransferChoice choice;
        choice.tf = transfer_function ? transfer_function : "";
        const SceneTransfer scene(choice, known);
        float lo, hi;
        renderer.value_range(&lo, &hi);
        std::vector<std::string> notes;
        const TransferTable table = scene.table(lo, hi, &notes);
        hso_render_desc rd = *render;
        const hso_camera zero{};
        if (std::memcmp(&rd.camera, &zero, sizeof zero) == 0)  // hso-render's default camera
            rd.camera = render_camera(RenderOptions{}, volume, 0);
        std::vector<float> rgba(size_t(image->width) * image->height * 4);
        renderer.render(table.desc(), rd, image->width, image->height, rgba.data());
        // All or nothing: the caller's image is written only now.
        const size_t row = size_t(image->width) * 4;
        for (uint32_t y = 0; y < image->height; ++y) {
            unsigned char *out = static_cast<unsigned char *>(image->pixels) + y * stride;
            if (image->format == HSO_FORMAT_RGBA32F) std::memcpy(out, rgba.data() + y * row, row * sizeof(float));
            else rgba8_from_float(rgba.data() + y * row, row, out);
        }
        if (report) {
            const BrickReport &r = renderer.report();
            hso_io_brick_report out{};
            out.brick_count = uint32_t(r.bricks.size());
            out.samples = r.totals.samples;
            out.lattice_points = r.totals.lattice_points;
            out.least_brick_samples = UINT64_MAX;
            for (const BrickRun &run : r.bricks) {
                out.least_brick_samples = std::min(out.least_brick_samples, run.stats.samples);
                out.most_brick_samples = std::max(out.most_brick_samples, run.stats.samples);
            }
            out.work_balance = r.work_balance;
            out.largest_brick_bytes = r.largest_brick_bytes;
            out.peak_resident_bytes = r.peak_resident_bytes;
            out.decoded_copy_bytes = r.decoded_copy ? r.copy_bytes : 0;
            out.milliseconds = (seconds_now() - start) * 1e3;
            *report = out;
        }
    });
}

}  // extern "C"
