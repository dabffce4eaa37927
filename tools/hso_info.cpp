// hso-info: what a volume file holds, and what the engine would need to render it.
#include <cstdio>
#include <cstring>

#include "common/core/cli.h"
#include "common/core/engine_session.h"
#include "common/oiio/slice_stack_reader.h"
#ifdef HSO_HAVE_DICOM
#include "common/gdcm/dicom_reader.h"
#endif
#include "common/core/json_writer.h"
#include "common/core/volume_statistics.h"
#include "common/zlib/volume_file.h"

using namespace hso_tools;

namespace {

const char *kUsage = R"(usage: hso-info VOLUME [options]

VOLUME is a raw file named NAME_XxYxZ_TYPE.raw[.gz] (or give --dims and --type), a NRRD
(.nrrd/.nhdr), MetaImage (.mha/.mhd) or NIfTI-1 (.nii/.nii.gz) file, a DICOM series (its
directory, or one .dcm file), or a directory or printf pattern (slice_%03d.png) of 2D TIFF/PNG
slices.

  --dims X Y Z  --type uint8|uint16|int16|float32  --spacing X Y Z   (as for hso-render)
  --series N|UID  which DICOM series of a directory holding several (they are listed)
  --max-voxels N  refuse volumes (a header's claim) of more voxels (default 4294967296 = 2^32)
  --levels N    octree levels for the memory estimate (6)
  --threads N   workers for the memory estimate (2)
  --json        print JSON instead of text
)";

struct Options {
    std::string path;
    VolumeOverrides overrides;
    uint32_t levels = 0, threads = 2;
    bool json = false;
};

Options parse(int argc, char **argv) {
    Options o;
    ArgReader r(argc, argv);
    std::string a;
    while (r.next(&a)) {
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (read_volume_option(r, a, &o.overrides)) {
        } else if (a == "--levels") o.levels = r.integer(a, 1, HSO_MAX_OCTREE_LEVELS);
        else if (a == "--threads") o.threads = r.integer(a, 1, HSO_MAX_WORKERS);
        else if (a == "--json") o.json = true;
        else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "' (see --help)");
        else if (o.path.empty()) o.path = a;
        else throw UsageError("more than one volume given: '" + o.path + "' and '" + a + "'");
    }
    if (o.path.empty()) throw UsageError("no volume given (see --help)");
    return o;
}

hso_memory_requirements requirements(const VolumeFile &v, const Options &o, bool distance_map) {
    hso_engine_desc desc{};
    desc.volume.voxels = v.voxels();
    desc.volume.type = v.type;
    for (int a = 0; a < 3; ++a) {
        desc.volume.dims[a] = v.dims[a];
        desc.volume.spacing[a] = v.spacing[a];
    }
    desc.worker_count = o.threads;
    desc.octree_levels = o.levels;
    desc.build_distance_map = distance_map ? 1 : 0;
    hso_memory_requirements req{};
    check(hso_engine_memory_requirements(&desc, &req), "engine memory query");
    return req;
}

std::string mib(uint64_t bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / (1024.0 * 1024.0));
    return buf;
}

void print_text(const VolumeFile &v, const VolumeStatistics &s, const hso_memory_requirements &plain,
                const hso_memory_requirements &dm) {
    const uint64_t n = v.voxel_count();
    std::printf("file        %s\n", v.path.c_str());
    std::printf("format      %s\n", v.format.c_str());
    std::printf("dims        %u x %u x %u (%llu voxels)\n", v.dims[0], v.dims[1], v.dims[2],
                static_cast<unsigned long long>(n));
    std::printf("type        %s (%s of voxels)\n", voxel_type_name(v.type), mib(n * v.voxel_bytes()).c_str());
    std::printf("spacing     %g x %g x %g\n", double(v.spacing[0]), double(v.spacing[1]), double(v.spacing[2]));
    // (A file that gives one has it in a note below.)
    if (!v.orientation.given) std::printf("orientation %s\n", orientation_text(v.orientation).c_str());
    if (s.is_float) {
        std::printf("values      %g .. %g (finite), mean %g, %.2f%% exactly 0\n", s.float_min, s.float_max, s.mean,
                    n ? 100.0 * double(s.zero) / double(n) : 0.0);
        std::printf("non-finite  %llu NaN, %llu infinite (hso.h, FLOAT VOXELS: classified at the table's ends)\n",
                    static_cast<unsigned long long>(s.nan), static_cast<unsigned long long>(s.infinite));
    } else {
        std::printf("values      %d .. %d, mean %.2f, %.2f%% exactly 0\n", s.min, s.max, s.mean,
                    n ? 100.0 * double(s.zero) / double(n) : 0.0);
        std::printf("percentiles p1 %d, p10 %d, p50 %d, p90 %d, p99 %d\n", s.p1, s.p10, s.p50, s.p90, s.p99);
        std::printf("histogram\n");
    }
    uint64_t most = 1;
    for (const HistogramBin &b : s.bins) most = b.count > most ? b.count : most;
    for (const HistogramBin &b : s.bins) {
        const int bar = int(40.0 * double(b.count) / double(most) + 0.5);
        std::printf("  %6d .. %-6d %6.2f%% %.*s\n", b.lo, b.hi, n ? 100.0 * double(b.count) / double(n) : 0.0, bar,
                    "########################################");
    }
    for (const std::string &note : v.notes) std::printf("note        %s\n", note.c_str());
    std::printf("engine memory (the octree and half-skewed overlay are always built)\n");
    std::printf("  accel none, octree, half-skewed  %12llu bytes (%s)\n",
                static_cast<unsigned long long>(plain.size), mib(plain.size).c_str());
    std::printf("  accel distance-map               %12llu bytes (%s)\n",
                static_cast<unsigned long long>(dm.size), mib(dm.size).c_str());
    std::printf("  parts: octree %llu, half-skewed %llu, templates %llu, transfer function %llu, "
                "distance map %llu, scratch %llu\n",
                static_cast<unsigned long long>(dm.octree_bytes), static_cast<unsigned long long>(dm.half_skewed_bytes),
                static_cast<unsigned long long>(dm.template_bytes),
                static_cast<unsigned long long>(dm.transfer_function_bytes),
                static_cast<unsigned long long>(dm.distance_map_bytes), static_cast<unsigned long long>(dm.scratch_bytes));
}

void print_json(const VolumeFile &v, const VolumeStatistics &s, const hso_memory_requirements &plain,
                const hso_memory_requirements &dm) {
    JsonWriter j;
    j.begin_object();
    j.value("file", v.path).value("format", v.format).value("name", v.name);
    j.begin_array("dims");
    for (uint32_t d : v.dims) j.value(nullptr, d);
    j.end_array();
    j.value("type", voxel_type_name(v.type));
    j.begin_array("spacing");
    for (float sp : v.spacing) j.value(nullptr, double(sp));
    j.end_array();
    // Where the file puts the volume in patient LPS, as hso_volume_desc takes it (row-major
    // direction; the identity and 0, from_file false, when the file says nothing).
    j.begin_object("orientation").value("from_file", v.orientation.given).value("source", v.orientation.source)
        .value("axes", axis_codes(v.orientation));
    j.end_object();
    j.begin_array("direction");
    for (const auto &row : v.orientation.direction)
        for (double x : row) j.value(nullptr, x);
    j.end_array().begin_array("origin");
    for (double x : v.orientation.origin) j.value(nullptr, x);
    j.end_array();
    if (s.is_float) {
        j.begin_object("values")
            .value("min", s.float_min).value("max", s.float_max).value("mean", s.mean).value("zero", s.zero)
            .value("nan", s.nan).value("infinite", s.infinite)
            .end_object();
    } else
    j.begin_object("values")
        .value("min", double(s.min)).value("max", double(s.max)).value("mean", s.mean).value("zero", s.zero)
        .value("p1", double(s.p1)).value("p10", double(s.p10)).value("p50", double(s.p50))
        .value("p90", double(s.p90)).value("p99", double(s.p99))
        .end_object();
    j.begin_array("histogram");
    for (const HistogramBin &b : s.bins)
        j.begin_object().value("lo", double(b.lo)).value("hi", double(b.hi)).value("count", b.count).end_object();
    j.end_array();
    j.begin_array("notes");
    for (const std::string &note : v.notes) j.value(nullptr, note);
    j.end_array();
    j.begin_object("memory_bytes")
        .value("none", uint64_t(plain.size)).value("octree", uint64_t(plain.size))
        .value("half_skewed", uint64_t(plain.size)).value("distance_map", uint64_t(dm.size))
        .end_object();
    j.end_object();
    std::printf("%s\n", j.str().c_str());
}

int run(int argc, char **argv) {
    enable_slice_stacks();
#ifdef HSO_HAVE_DICOM
    enable_dicom();
#endif
    const Options o = parse(argc, argv);
    const VolumeFile v = load_volume(o.path, o.overrides);
    const VolumeStatistics s = volume_statistics(v);
    const hso_memory_requirements plain = requirements(v, o, false), dm = requirements(v, o, true);
    if (o.json) print_json(v, s, plain, dm);
    else print_text(v, s, plain, dm);
    return 0;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-info", run, argc, argv); }
