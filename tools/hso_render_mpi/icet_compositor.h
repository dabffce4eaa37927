// Sort-last compositing of the processes' brick images with IceT (Sandia's Image Composition
// Engine for Tiles, as ParaView uses it): one tile, the whole image, shown on rank 0; blend mode
// on RGBA32F premultiplied colour, no depth; ordered compositing in the bricks' visibility
// order. IceT sends only each image's active pixels (alpha > 0, run-length encoded), inside the
// rectangle a process says holds its pixels, and splits the blending among the processes (the
// single-image strategy: radix-k by default, binary swap, tree...).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hso_mpi {

struct CompositeStats {
    double wall_ms = 0;       // this process's time in icetCompositeImage
    double blend_ms = 0;      // of which IceT spent blending (ICET_BLEND_TIME)
    double compress_ms = 0;   // and compressing and decompressing (ICET_COMPRESS_TIME)
    uint64_t bytes_sent = 0;  // by this process (ICET_BYTES_SENT)
    uint32_t viewport[4] = {0, 0, 0, 0};  // the rectangle of this process's pixels: x, y, w, h
};

class IceTCompositor {
   public:
    // strategy: "radixk", "bswap", "tree", "radixkr", "bswap-folding" or "automatic" (IceT's
    // single-image strategies); throws hso_tools::UsageError for another name.
    IceTCompositor(MPI_Comm comm, uint32_t width, uint32_t height, const std::string &strategy);
    ~IceTCompositor();
    IceTCompositor(const IceTCompositor &) = delete;
    IceTCompositor &operator=(const IceTCompositor &) = delete;

    // Composites every process's image (premultiplied RGBA32F, width x height, rows as the
    // engine writes them, over a zero background) front to back in `order` (ranks, front
    // first). Collective. On rank 0, `out` (width x height x 4 floats) receives the result,
    // C = C_front + (1 - alpha_front) C_back folded over the order; elsewhere it is not touched.
    CompositeStats composite(const float *rgba, const std::vector<int> &order, float *out);
    const char *strategy_name() const;

   private:
    void *communicator_ = nullptr;  // IceTCommunicator (a pointer in IceT)
    void *context_ = nullptr;       // IceTContext
    uint32_t width_, height_;
    int rank_ = 0;
};

}  // namespace hso_mpi
