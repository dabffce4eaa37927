// hso-render-mpi: sort-last parallel rendering under MPI. Each process (rank) reads only its
// brick of the volume file (plus ghost voxels), renders it with the global camera into
// premultiplied RGBA32F over nothing, and IceT composites the images in the bricks' visibility
// order; rank 0 puts the result over the background and writes the image.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/core/brick_layout.h"
#include "common/core/byte_size.h"
#include "common/core/datasets.h"
#include "common/core/engine_session.h"
#include "common/core/json_writer.h"
#include "common/core/process_memory.h"
#include "common/core/render_options.h"
#include "common/core/scene_transfer_function.h"
#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "common/core/work_grid.h"
#include "common/oiio/image_file.h"
#include "common/zlib/box_source.h"
#include "common/zlib/brick_render.h"
#include "common/zlib/volume_scan.h"
#include "icet_compositor.h"
#include "rank_agreement.h"

using namespace hso_tools;
using hso_mpi::check_same_arguments;
using hso_mpi::check_same_volume;

namespace {

const char *kUsage = R"(usage: mpirun -np N hso-render-mpi VOLUME [options]

Renders VOLUME as N bricks, one per MPI process, and composites them with IceT: each process
reads only its brick and two layers of ghost voxels from the file (raw .raw/.raw.gz named
NAME_XxYxZ_TYPE, NRRD, MetaImage or NIfTI-1; a compressed file is decoded once, by rank 0, into
a temporary stored file the ranks read their bricks from), so the volume need not fit one
process. The picture is hso-render's with the same options, up to float rounding
(docs/DESIGN.md "Bricks"); rank 0 writes it.

Takes hso-render's volume, transfer function, camera, image and rendering options:
  --dims --type --spacing  --max-voxels (a cap on each brick)  --tf --opaque
  --azimuth --elevation --distance --fov --ortho --pan
  --view --up  --size WxH  -o OUT.png|.exr|.tif  --background  --step --shade --no-jitter
  --clip --crop  --accel --leap --resume --levels --simd --max-samples  --frames --json --quiet
with these differences:
  --termination A (1: each brick stops a ray on its own opacity, so below 1 the picture
                  differs from hso-render's by up to 1 - A where a ray crosses several bricks)
  --threads N     (1: workers per process; one process per core is the usual choice)
  --composite radixk|bswap|tree|radixkr|bswap-folding|automatic (radixk: IceT's single-image
                  compositing strategy)
  --cut work|voxels (work: bricks of equal expected samples under the transfer function and the
                  camera, from one pass over the file that the ranks share; voxels: equal voxels)
  --temp-dir DIR  (where a compressed file's decoded copy goes: $TMPDIR or /tmp; the ranks must
                  all see it, so on several machines a shared file system)
Not available with bricks: --mode mip|minip, --preintegrate, --labels, --turntable.
)";

struct Options : RenderOptions {
    std::string strategy = "radixk";
    bool help = false;
};

Options parse(int argc, char **argv) {
    Options o;
    o.termination = 1.0f;
    o.threads = 1;
    ArgReader r(argc, argv);
    std::string a;
    while (r.next(&a)) {
        if (a == "-h" || a == "--help") {
            o.help = true;  // printed by rank 0; every rank then leaves through MPI_Finalize
            return o;
        } else if (a == "--composite") o.strategy = r.value(a);
        else if (a == "--mode" || a == "--preintegrate" || a == "--labels" || a == "--turntable")
            throw UsageError(a + " is not available in hso-render-mpi (a projection or a pre-integrated segment "
                                 "spans bricks; labels and turntables are hso-render's)");
        else if (!read_render_option(r, a, &o)) throw UsageError("unknown option '" + a + "' (see --help)");
    }
    finish_render_options(&o);
    if (o.cut.empty()) o.cut = "work";
    return o;
}

// Every process stops when one fails, so none waits forever in a collective call that the
// others have left: a phase's outcome is agreed on (the worst exit code) before the next begins.
// Each failing process prints its own message, except usage errors, which every process finds
// alike and rank 0 prints once.
struct Stop {
    int exit_code;
};

template <class Phase>
void collectively(int rank, Phase &&phase) {
    int code = 0;
    std::string message;
    try {
        phase();
    } catch (const ToolError &e) {
        code = e.exit_code;
        message = e.what();
    } catch (const std::exception &e) {
        code = 1;
        message = e.what();
    }
    int worst = code;
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (code && (code != 2 || rank == 0))
        std::fprintf(stderr, "hso-render-mpi: %s%s\n", code == 2 ? "" : ("rank " + std::to_string(rank) + ": ").c_str(),
                     message.c_str());
    if (worst) throw Stop{worst};
}

struct FrameTimes {
    std::vector<double> render_ms, composite_ms, frame_ms;
};

// What a rank reports to rank 0 (medians of its frames): all doubles, so MPI sends it as such.
struct RankReport {
    double render_ms, composite_ms, bytes_sent, blend_ms, compress_ms;
    double voxel_bytes, engine_bytes, load_ms, file_bytes_read, bytes_decompressed;
    double samples, lattice_points, estimated_work, scan_ms, scan_bytes;  // (counts below 2^53: exact)
    double peak_resident;  // the rank's peak resident size so far (getrusage)
};
constexpr int kReportDoubles = int(sizeof(RankReport) / sizeof(double));

int run(int argc, char **argv, int rank, int ranks) {
    Options o;
    collectively(rank, [&] {
        check_same_arguments(std::vector<std::string>(argv + 1, argv + argc), MPI_COMM_WORLD);
        o = parse(argc, argv);
        if (rank == 0 && !o.help && !o.output.empty())
            check_image_outputs({o.output}, o.width, o.height, wants_float_pixels(o.output));
    });
    if (o.help) {
        if (rank == 0) std::fputs(kUsage, stdout);
        return 0;
    }

    // Open the file on every rank; a compressed payload is decoded once, by rank 0, into a
    // temporary stored copy that every rank then reads its brick from (its name removed once
    // all hold it open); cut by work, the pass that gives the work grid comes with it.
    const bool by_work = o.cut == "work";
    std::unique_ptr<BoxSource> source;
    std::unique_ptr<PayloadCopy> copy;
    std::unique_ptr<PayloadCopyReader> copy_reader;
    std::unique_ptr<WorkGrid> grid;
    const uint64_t slab_bytes = uint64_t(32) << 20;
    double scan_ms = 0;
    uint64_t scan_bytes = 0;
    std::string copy_dir = o.temp_dir.empty() ? default_temporary_directory() : o.temp_dir;
    collectively(rank, [&] {
        source = std::make_unique<BoxSource>(o.volume_path, o.overrides);
    });
    collectively(rank, [&] { check_same_volume(source->info(), MPI_COMM_WORLD); });
    collectively(rank, [&] {
        if (by_work) grid = std::make_unique<WorkGrid>(source->info().dims);
    });
    const double scan_start = MPI_Wtime();
    const bool compressed = source->compressed();
    if (compressed) {
        collectively(rank, [&] {
            if (rank != 0) return;
            copy = std::make_unique<PayloadCopy>(copy_dir, source->payload_bytes(),
                                                 o.volume_path + " (compressed) read brick by brick", true);
            scan_bytes = decode_to_copy(source.get(), copy.get(), grid.get(), slab_bytes);
        });
        std::string name = rank == 0 ? copy->name() : std::string();
        unsigned long long length = name.size();
        MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
        name.resize(size_t(length));
        MPI_Bcast(&name[0], int(length), MPI_CHAR, 0, MPI_COMM_WORLD);
        collectively(rank, [&] {
            if (rank == 0) return;
            copy_reader = std::make_unique<PayloadCopyReader>(name);
            source->read_from_copy(copy_reader->read_path());
        });
        if (rank == 0) copy->remove_name();  // every rank holds it open: it goes when they exit
    } else if (by_work) {
        collectively(rank, [&] {  // each rank its share of the slices
            const uint32_t z = source->info().dims[2];
            const uint32_t z0 = uint32_t(uint64_t(z) * uint32_t(rank) / uint32_t(ranks)),
                           z1 = uint32_t(uint64_t(z) * uint32_t(rank + 1) / uint32_t(ranks));
            if (z0 < z1) scan_bytes = scan_slices(*source, grid.get(), z0, z1, slab_bytes);
        });
    }
    if (by_work) {  // the cells' ranges of every rank's slices (rank 0's alone for a compressed file)
        MPI_Allreduce(MPI_IN_PLACE, grid->lo.data(), int(grid->lo.size()), MPI_FLOAT, MPI_MIN, MPI_COMM_WORLD);
        MPI_Allreduce(MPI_IN_PLACE, grid->hi.data(), int(grid->hi.size()), MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
    }
    scan_ms = (MPI_Wtime() - scan_start) * 1e3;
    VolumeFile whole = source->info();

    // hso-render's transfer function, fitted to the whole volume's value range: from the work
    // grid, or else every brick's range (ghosts included) reduced once the engines are built.
    const DatasetInfo *known = find_dataset(whole.name);
    std::unique_ptr<SceneTransfer> scene_tf;
    collectively(rank, [&] { scene_tf = std::make_unique<SceneTransfer>(transfer_choice(o, HSO_MODE_COMPOSITE), known); });
    const std::string tf_name = scene_tf->source();
    std::vector<std::string> ignored;
    std::vector<std::string> *notes = rank == 0 ? &whole.notes : &ignored;
    TransferTable table;
    hso_render_desc rd = render_desc(o, render_camera(o, whole, o.azimuth));
    BrickLayout layout;
    WorkMap work;
    collectively(rank, [&] {
        if (by_work) {
            float lo, hi;
            grid->value_range(&lo, &hi);
            table = scene_tf->table(lo, hi, notes);
            layout = cut_by_work(*grid, table.desc(), whole, rd, o.width, o.height,
                                 [&](const WorkMap &w) { return split_volume(whole.dims, uint32_t(ranks), 2, &w); },
                                 &work);
        } else {
            layout = split_volume(whole.dims, uint32_t(ranks), 2);  // two ghost layers: shading reads them
        }
    });
    grid.reset();

    // This rank's brick and its engine.
    VolumeFile brick;
    std::unique_ptr<EngineSession> session;
    double load_ms = 0, create_ms = 0;
    BoxReadStats read;
    const Brick &own = layout.bricks[size_t(rank)];
    collectively(rank, [&] {
        double t = MPI_Wtime();
        brick = source->read(own.stored, &read);
        load_ms = (MPI_Wtime() - t) * 1e3;
        t = MPI_Wtime();
        session = std::make_unique<EngineSession>(brick, o.threads, o.levels, o.accel == HSO_ACCEL_DISTANCE_MAP,
                                                  o.simd, false, &own.owned);
        create_ms = (MPI_Wtime() - t) * 1e3;
    });
    collectively(rank, [&] {
        if (!by_work) {
            const hso_engine_info built = session->info();
            float range[2] = {-built.value_min, built.value_max};
            MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
            table = scene_tf->table(-range[0], range[1], notes);
        }
        const hso_transfer_function_desc tfd = table.desc();
        check(hso_engine_set_transfer_function(session->get(), &tfd), "transfer function " + tf_name);
    });
    if (rank == 0) {
        if (copy)
            whole.notes.push_back(o.volume_path + " is compressed: rank 0 decoded it once into a temporary file of " +
                                  byte_size_text(source->payload_bytes()) + " in " + copy_dir +
                                  " (removed on exit), from which every rank read only its brick");
    }

    const float background[4] = {o.background[0], o.background[1], o.background[2], o.background[3]};
    std::memset(rd.background, 0, sizeof rd.background);  // bricks composite over nothing
    const std::vector<int> order = visibility_order(layout, rd.camera, whole);

    std::vector<float> pixels(size_t(o.width) * o.height * 4), composited(rank == 0 ? pixels.size() : 0);
    hso_image image{};
    image.width = o.width;
    image.height = o.height;
    image.format = HSO_FORMAT_RGBA32F;
    image.pixels = pixels.data();
    std::unique_ptr<hso_mpi::IceTCompositor> compositor;
    collectively(rank, [&] { compositor = std::make_unique<hso_mpi::IceTCompositor>(MPI_COMM_WORLD, o.width, o.height, o.strategy); });

    FrameTimes times;
    hso_render_stats stats{};
    hso_mpi::CompositeStats composite{};
    for (uint32_t f = 0; f < o.frames; ++f) {
        MPI_Barrier(MPI_COMM_WORLD);
        const double t0 = MPI_Wtime();
        collectively(rank, [&] {
            check_render(hso_render(session->get(), &rd, &image, &stats), o.max_samples, whole);
        });
        const double t1 = MPI_Wtime();
        collectively(rank, [&] { composite = compositor->composite(pixels.data(), order, composited.data()); });
        const double t2 = MPI_Wtime();
        times.render_ms.push_back(double(stats.nanoseconds) * 1e-6);
        times.composite_ms.push_back((t2 - t1) * 1e3);
        times.frame_ms.push_back((t2 - t0) * 1e3);
    }

    // Rank 0: over the background, as the engine's last step does (store_pixel).
    collectively(rank, [&] {
        if (rank != 0 || o.output.empty()) return;
        const bool is_float = wants_float_pixels(o.output);
        for (size_t p = 0; p < composited.size(); p += 4) {
            const float behind = 1.0f - composited[p + 3];
            for (int c = 0; c < 4; ++c) composited[p + size_t(c)] = composited[p + size_t(c)] + behind * background[c];
        }
        std::vector<unsigned char> bytes(is_float ? 0 : composited.size());
        if (!is_float) rgba8_from_float(composited.data(), composited.size(), bytes.data());
        write_image(o.output, o.width, o.height, is_float ? static_cast<const void *>(composited.data()) : bytes.data(),
                    is_float);
    });

    // What each rank did, gathered on rank 0: medians of its frames.
    const RankReport mine{median(times.render_ms), median(times.composite_ms), double(composite.bytes_sent),
                          composite.blend_ms, composite.compress_ms, double(brick.voxel_count() * brick.voxel_bytes()),
                          double(session->requirements().size), load_ms,
                          double(read.stored_bytes + read.compressed_bytes), double(read.decoded_bytes),
                          double(stats.samples), double(stats.lattice_points),
                          by_work ? work.box_work(own.owned) : 0.0, scan_ms, double(scan_bytes),
                          double(peak_resident_bytes())};
    std::vector<RankReport> all(rank == 0 ? size_t(ranks) : 0);
    MPI_Gather(&mine, kReportDoubles, MPI_DOUBLE, all.data(), kReportDoubles, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    uint64_t counts[3] = {stats.lattice_points, stats.samples, stats.node_visits};
    MPI_Reduce(rank == 0 ? MPI_IN_PLACE : counts, counts, 3, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank != 0) return 0;

    double render_max = 0, least = HUGE_VAL, most = 0, least_work = HUGE_VAL, most_work = 0, scan_max = 0;
    for (const RankReport &x : all) {
        render_max = std::max(render_max, x.render_ms);
        least = std::min(least, x.samples);
        most = std::max(most, x.samples);
        least_work = std::min(least_work, x.estimated_work);
        most_work = std::max(most_work, x.estimated_work);
        scan_max = std::max(scan_max, x.scan_ms);
    }
    const double balance = most > 0 ? least / most : 1.0, estimated_balance = most_work > 0 ? least_work / most_work : 1.0;
    const hso_engine_info info = session->info();
    if (o.json) {
        JsonWriter j;
        j.begin_object();
        j.value("dataset", whole.name).value("file", whole.path).value("ranks", uint64_t(ranks));
        j.begin_array("dims");
        for (uint32_t d : whole.dims) j.value(nullptr, d);
        j.end_array();
        j.value("type", voxel_type_name(whole.type));
        j.begin_object("settings")
            .value("width", o.width).value("height", o.height)
            .value("projection", o.ortho ? "orthographic" : "perspective")
            .value("azimuth", o.azimuth).value("elevation", o.elevation).value("distance", o.distance)
            .value("step", double(o.step)).value("termination", double(o.termination)).value("shade", o.shade)
            .value("tf", tf_name).value("accel", accel_name(o.accel)).value("threads", o.threads)
            .value("simd", simd_name(info.simd)).value("frames", o.frames)
            .value("composite", compositor->strategy_name()).value("cut", o.cut)
            .end_object();
        j.value("work_balance", balance).value("estimated_balance", estimated_balance);
        j.begin_object("compressed_input").value("decoded_copy", compressed);
        if (compressed) j.value("directory", copy_dir).value("copy_bytes", source->payload_bytes());
        j.end_object();
        j.begin_object("stats")
            .value("lattice_points", counts[0]).value("samples", counts[1]).value("node_visits", counts[2])
            .end_object();
        j.begin_object("timings_ms")
            .value("frame_median", median(times.frame_ms))
            .value("render_median_slowest_rank", render_max)
            .value("composite_median", median(times.composite_ms))
            .value("scan", scan_max);
        j.begin_array("frames");
        for (double t : times.frame_ms) j.value(nullptr, t);
        j.end_array().end_object();
        j.begin_array("bricks");
        for (int r = 0; r < ranks; ++r) {
            const Brick &b = layout.bricks[size_t(r)];
            const RankReport &x = all[size_t(r)];
            j.begin_object();
            j.begin_array("owned");
            for (int a = 0; a < 3; ++a) j.value(nullptr, b.owned.first[a]).value(nullptr, b.owned.end[a]);
            j.end_array().begin_array("stored");
            for (int a = 0; a < 3; ++a) j.value(nullptr, b.stored.first[a]).value(nullptr, b.stored.end[a]);
            j.end_array();
            j.value("voxel_bytes", uint64_t(x.voxel_bytes)).value("engine_bytes", uint64_t(x.engine_bytes))
                .value("load_ms", x.load_ms).value("file_bytes_read", uint64_t(x.file_bytes_read))
                .value("bytes_decompressed", uint64_t(x.bytes_decompressed)).value("render_ms", x.render_ms)
                .value("composite_ms", x.composite_ms).value("bytes_sent", uint64_t(x.bytes_sent))
                .value("blend_ms", x.blend_ms).value("compress_ms", x.compress_ms)
                .value("samples", uint64_t(x.samples)).value("lattice_points", uint64_t(x.lattice_points))
                .value("estimated_work", x.estimated_work).value("scan_bytes_read", uint64_t(x.scan_bytes))
                .value("peak_resident_bytes", uint64_t(x.peak_resident));
            j.end_object();
        }
        j.end_array();
        j.begin_array("order");
        for (int r : order) j.value(nullptr, uint64_t(r));
        j.end_array();
        j.begin_array("notes");
        for (const std::string &note : whole.notes) j.value(nullptr, note);
        j.end_array();
        j.value("output", o.output);
        j.end_object();
        std::printf("%s\n", j.str().c_str());
    } else if (!o.quiet) {
        uint64_t sent = 0;
        for (const RankReport &x : all) sent = std::max(sent, uint64_t(x.bytes_sent));
        std::printf("%s %ux%u, %d bricks (%s cut): %.1f ms a frame (median of %u): render %.1f ms (slowest rank), "
                    "composite %.1f ms (IceT %s, at most %llu bytes sent by a rank), %llu samples, work balance "
                    "%.2f%s%s\n",
                    whole.name.c_str(), o.width, o.height, ranks, by_work ? "work" : "voxel", median(times.frame_ms),
                    o.frames, render_max, median(times.composite_ms), compositor->strategy_name(),
                    static_cast<unsigned long long>(sent), static_cast<unsigned long long>(counts[1]), balance,
                    o.output.empty() ? "" : " -> ", o.output.c_str());
        for (const std::string &note : whole.notes) std::fprintf(stderr, "hso-render-mpi: note: %s\n", note.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    int code = 0;
    try {
        code = run(argc, argv, rank, ranks);
    } catch (const Stop &stop) {
        code = stop.exit_code;
    }
    MPI_Finalize();
    return code;
}
