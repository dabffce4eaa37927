#include "icet_compositor.h"

#include <IceT.h>
#include <IceTMPI.h>

#include <algorithm>

#include "common/core/render_options.h"
#include "common/core/tool_error.h"

namespace hso_mpi {

namespace {

IceTEnum strategy_enum(const std::string &name) {
    return hso_tools::pick<IceTEnum>("--composite", name,
                                     {{"radixk", ICET_SINGLE_IMAGE_STRATEGY_RADIXK},
                                      {"bswap", ICET_SINGLE_IMAGE_STRATEGY_BSWAP},
                                      {"tree", ICET_SINGLE_IMAGE_STRATEGY_TREE},
                                      {"radixkr", ICET_SINGLE_IMAGE_STRATEGY_RADIXKR},
                                      {"bswap-folding", ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING},
                                      {"automatic", ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC}});
}

// The smallest rectangle holding every pixel with a non-zero channel (x, y, width, height), in
// the rows as stored; a 1 x 1 rectangle of a zero pixel when there is none, so IceT still gets a
// valid (and empty) image from this process.
void active_rectangle(const float *rgba, uint32_t width, uint32_t height, uint32_t rect[4]) {
    uint32_t x0 = width, x1 = 0, y0 = height, y1 = 0;
    for (uint32_t y = 0; y < height; ++y) {
        const float *row = rgba + size_t(y) * width * 4;
        for (uint32_t x = 0; x < width; ++x) {
            const float *p = row + 4 * size_t(x);
            if (p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f && p[3] == 0.0f) continue;
            x0 = std::min(x0, x);
            x1 = std::max(x1, x + 1);
            y0 = std::min(y0, y);
            y1 = std::max(y1, y + 1);
        }
    }
    if (x0 >= x1) {
        x0 = y0 = 0;
        x1 = y1 = 1;
    }
    rect[0] = x0;
    rect[1] = y0;
    rect[2] = x1 - x0;
    rect[3] = y1 - y0;
}

}  // namespace

IceTCompositor::IceTCompositor(MPI_Comm comm, uint32_t width, uint32_t height, const std::string &strategy)
    : width_(width), height_(height) {
    const IceTEnum single = strategy_enum(strategy);
    MPI_Comm_rank(comm, &rank_);
    IceTCommunicator c = icetCreateMPICommunicator(comm);
    communicator_ = c;
    context_ = icetCreateContext(c);
    icetDiagnostics(ICET_DIAG_ERRORS | ICET_DIAG_ALL_NODES);
    icetResetTiles();
    icetAddTile(0, 0, IceTSizeType(width), IceTSizeType(height), 0);
    // One tile: the sequential strategy hands it straight to the single-image strategy.
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(single);
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);
    icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_FLOAT);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);
    icetEnable(ICET_ORDERED_COMPOSITE);
    icetDisable(ICET_CORRECT_COLORED_BACKGROUND);  // the background is composited by the caller
}

IceTCompositor::~IceTCompositor() {
    icetDestroyContext(static_cast<IceTContext>(context_));
    icetDestroyMPICommunicator(static_cast<IceTCommunicator>(communicator_));
}

const char *IceTCompositor::strategy_name() const { return icetGetSingleImageStrategyName(); }

CompositeStats IceTCompositor::composite(const float *rgba, const std::vector<int> &order, float *out) {
    CompositeStats stats;
    active_rectangle(rgba, width_, height_, stats.viewport);
    const IceTInt viewport[4] = {IceTInt(stats.viewport[0]), IceTInt(stats.viewport[1]), IceTInt(stats.viewport[2]),
                                 IceTInt(stats.viewport[3])};
    // IceT learns where a process's pixels lie from its geometry's bounds under the projection.
    // With identity matrices the bounds are in normalized device coordinates: the rectangle
    // itself (IceT's y counts rows the way the buffer stores them, whichever way that is).
    const double sx = 2.0 / width_, sy = 2.0 / height_;
    icetBoundingBoxd(viewport[0] * sx - 1.0, (viewport[0] + viewport[2]) * sx - 1.0, viewport[1] * sy - 1.0,
                     (viewport[1] + viewport[3]) * sy - 1.0, -0.5, 0.5);
    const std::vector<IceTInt> ranks(order.begin(), order.end());
    icetCompositeOrder(ranks.data());
    const IceTDouble identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const IceTFloat background[4] = {0, 0, 0, 0};
    const double t0 = MPI_Wtime();
    const IceTImage image = icetCompositeImage(rgba, nullptr, viewport, identity, identity, background);
    stats.wall_ms = (MPI_Wtime() - t0) * 1e3;
    if (icetGetError() != ICET_NO_ERROR) throw hso_tools::ToolError("IceT compositing failed (see IceT's message above)");
    IceTDouble v = 0;
    icetGetDoublev(ICET_BLEND_TIME, &v);
    stats.blend_ms = v * 1e3;
    icetGetDoublev(ICET_COMPRESS_TIME, &v);
    stats.compress_ms = v * 1e3;
    icetGetDoublev(ICET_BYTES_SENT, &v);
    stats.bytes_sent = uint64_t(v);
    if (rank_ == 0) {
        if (icetImageIsNull(image) || uint32_t(icetImageGetWidth(image)) != width_ ||
            uint32_t(icetImageGetHeight(image)) != height_)
            throw hso_tools::ToolError("IceT returned no image of the tile on rank 0");
        icetImageCopyColorf(image, out, ICET_IMAGE_COLOR_RGBA_FLOAT);
    }
    return stats;
}

}  // namespace hso_mpi
