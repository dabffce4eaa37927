// hso-render-mpi's cut of a volume into bricks and their compositing order (tools/common/core/
// brick_layout.h): the owned boxes tile the volume, the ghosts are what the engine needs, and the
// order is front to back along every ray of the camera, wherever the eye is.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/core/brick_layout.h"
#include "common/core/tool_error.h"

using namespace hso_tools;

namespace {

uint64_t box_voxels(const VoxelBox &b) {
    return uint64_t(b.end[0] - b.first[0]) * (b.end[1] - b.first[1]) * (b.end[2] - b.first[2]);
}

bool contains(const VoxelBox &b, const uint32_t v[3]) {
    for (int a = 0; a < 3; ++a)
        if (v[a] < b.first[a] || v[a] >= b.end[a]) return false;
    return true;
}

// Where a ray (index space) enters the box [first - 0.5, end - 0.5) per axis, or +inf if it
// misses; t >= 0 only (the part in front of the eye).
double entry(const VoxelBox &b, const double o[3], const double d[3]) {
    double t0 = 0, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        const double lo = b.first[a] - 0.5, hi = b.end[a] - 0.5;
        if (d[a] == 0) {
            if (o[a] < lo || o[a] >= hi) return INFINITY;
            continue;
        }
        double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 < t1 - 1e-9 ? t0 : INFINITY;
}

}  // namespace

TEST_CASE("bricks tile the volume: every voxel owned once, ghosts cut at the faces") {
    const uint32_t shapes[][3] = {{256, 256, 128}, {301, 324, 56}, {7, 5, 3}, {64, 1, 1}, {103, 94, 161}};
    for (const auto &dims : shapes)
        for (uint32_t count = 1; count <= 9; ++count) {
            CAPTURE(dims[0]);
            CAPTURE(dims[1]);
            CAPTURE(dims[2]);
            CAPTURE(count);
            const uint64_t total = uint64_t(dims[0]) * dims[1] * dims[2];
            if (count > total || (dims[1] == 1 && count > dims[0])) continue;
            const BrickLayout l = split_volume(dims, count, 2);
            REQUIRE(l.bricks.size() == count);
            uint64_t owned = 0;
            for (const Brick &b : l.bricks) {
                owned += box_voxels(b.owned);
                for (int a = 0; a < 3; ++a) {
                    CHECK(b.owned.first[a] < b.owned.end[a]);
                    CHECK(b.owned.end[a] <= dims[a]);
                    CHECK(b.stored.first[a] == (b.owned.first[a] >= 2 ? b.owned.first[a] - 2 : 0));
                    CHECK(b.stored.end[a] == std::min(dims[a], b.owned.end[a] + 2));
                }
            }
            CHECK(owned == total);
            // No voxel in two bricks (with the sum, every voxel in exactly one): sampled.
            std::mt19937 rng(count);
            for (int i = 0; i < 2000; ++i) {
                const uint32_t v[3] = {uint32_t(rng() % dims[0]), uint32_t(rng() % dims[1]), uint32_t(rng() % dims[2])};
                int holders = 0;
                for (const Brick &b : l.bricks) holders += contains(b.owned, v);
                CHECK(holders == 1);
            }
            // Bricks of equal work: the largest owns at most about twice the smallest's share
            // (rounding of thin slabs aside).
            uint64_t most = 0, least = total;
            for (const Brick &b : l.bricks) {
                most = std::max(most, box_voxels(b.owned));
                least = std::min(least, box_voxels(b.owned));
            }
            if (total / count >= 1000) CHECK(most <= 2 * least);
        }
    const uint32_t thin[3] = {3, 1, 1};
    CHECK_THROWS_AS(split_volume(thin, 4, 2), ToolError);
    CHECK_THROWS_AS(split_volume(thin, 0, 2), ToolError);
}

TEST_CASE("the compositing order is front to back along every ray") {
    const uint32_t dims[3] = {60, 40, 30};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (uint32_t count : {2u, 3u, 4u, 7u, 8u}) {
        const BrickLayout l = split_volume(dims, count, 1);
        for (int flip = 0; flip < 2; ++flip)
            for (int view = 0; view < 40; ++view) {
                VolumeFile v;
                std::copy(dims, dims + 3, v.dims);
                v.spacing[0] = 0.5f, v.spacing[1] = 1.0f, v.spacing[2] = 2.0f;
                if (flip) {  // x flipped, y and z swapped: index space is not the world's
                    v.orientation.direction[0][0] = -1;
                    v.orientation.direction[1][1] = v.orientation.direction[2][2] = 0;
                    v.orientation.direction[1][2] = v.orientation.direction[2][1] = 1;
                    v.orientation.origin[0] = 30;
                }
                hso_camera c{};
                c.projection = view % 2 ? HSO_PROJECTION_ORTHOGRAPHIC : HSO_PROJECTION_PERSPECTIVE;
                // Eyes outside and (every fourth view) inside the volume, in world units.
                const double reach = view % 4 == 0 ? 20 : 120;
                for (int a = 0; a < 3; ++a) {
                    c.position[a] = float(unit(rng) * reach + 15);
                    c.target[a] = float(15 + unit(rng) * 5);
                }
                const std::vector<int> order = visibility_order(l, c, v);
                std::vector<int> sorted = order;
                std::sort(sorted.begin(), sorted.end());
                for (uint32_t i = 0; i < count; ++i) REQUIRE(sorted[i] == int(i));
                std::vector<int> rank_of(count);
                for (uint32_t i = 0; i < count; ++i) rank_of[size_t(order[i])] = int(i);
                // Rays in index space: world -> frame with D^T, then / spacing.
                auto to_index = [&](const double w[3], bool direction, double out[3]) {
                    for (int b = 0; b < 3; ++b) {
                        out[b] = 0;
                        for (int a = 0; a < 3; ++a)
                            out[b] += v.orientation.direction[a][b] * (w[a] - (direction ? 0 : v.orientation.origin[a]));
                        out[b] /= v.spacing[b];
                    }
                };
                const double eye_w[3] = {c.position[0], c.position[1], c.position[2]};
                const double fwd_w[3] = {c.target[0] - eye_w[0], c.target[1] - eye_w[1], c.target[2] - eye_w[2]};
                for (int ray = 0; ray < 200; ++ray) {
                    double o[3], d[3], through[3];
                    const double p_w[3] = {15 + unit(rng) * 20, 15 + unit(rng) * 20, 15 + unit(rng) * 20};
                    if (c.projection == HSO_PROJECTION_ORTHOGRAPHIC) {
                        to_index(fwd_w, true, d);
                        to_index(p_w, false, through);
                        for (int a = 0; a < 3; ++a) o[a] = through[a] - 1e3 * d[a];
                    } else {
                        to_index(eye_w, false, o);
                        to_index(p_w, false, through);
                        for (int a = 0; a < 3; ++a) d[a] = through[a] - o[a];
                    }
                    std::vector<std::pair<double, int>> hits;
                    for (uint32_t b = 0; b < count; ++b) {
                        const double t = entry(l.bricks[b].owned, o, d);
                        if (std::isfinite(t)) hits.push_back({t, int(b)});
                    }
                    std::sort(hits.begin(), hits.end());
                    for (size_t i = 1; i < hits.size(); ++i) {
                        CAPTURE(count);
                        CAPTURE(view);
                        CAPTURE(flip);
                        CHECK(rank_of[size_t(hits[i - 1].second)] < rank_of[size_t(hits[i].second)]);
                    }
                }
            }
    }
}
