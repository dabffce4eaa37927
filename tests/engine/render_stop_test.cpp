// Stopping a render early (hso_render_desc.cancel and .max_samples): the outcome and what a
// stopped render writes are deterministic (every pixel the background, stats zeroed), the
// budget is decided on the whole render's samples for every accelerator and worker count, and a
// render far too long to finish stops (these cases would run for minutes if the workers did not
// look at the flag and the budget between rays).
#include <doctest/doctest.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "support/test_support.h"

using namespace hso_test;

namespace {

const float kBackground[4] = {0.25f, 0.5f, 0.0f, 1.0f};

struct Result {
    hso_status status;
    hso_render_stats stats;
    std::vector<float> pixels;
};

Result render(const Engine &e, hso_render_desc rd, uint32_t w, uint32_t h) {
    Result r;
    r.pixels.assign(size_t(w) * h * 4, -1.0f);
    hso_image im{r.pixels.data(), w, h, 0, HSO_FORMAT_RGBA32F};
    std::memset(&r.stats, 0x5A, sizeof r.stats);
    r.status = hso_render(e.get(), &rd, &im, &r.stats);
    return r;
}

// Every pixel holds the background (what an empty volume renders to) and the counters are zero.
void check_stopped(const Result &r) {
    bool background = true;
    for (size_t i = 0; i < r.pixels.size(); ++i) background = background && r.pixels[i] == kBackground[i % 4];
    CHECK(background);
    hso_render_stats zero{};
    CHECK(same_counters(r.stats, zero));
    CHECK(r.stats.nanoseconds == 0);
}

hso_render_desc scene(const Volume &v, hso_accelerator accel) {
    hso_render_desc rd{};
    rd.camera = orbit(v, 30, 20, 1.5, false);
    rd.accelerator = accel;
    rd.step = 0.25f;
    std::memcpy(rd.background, kBackground, sizeof kBackground);
    return rd;
}

Volume noise_ball() {
    return make_volume(HSO_VOXEL_UINT8, 40, 36, 32, [](uint32_t x, uint32_t y, uint32_t z) {
        const int dx = int(x) - 20, dy = int(y) - 18, dz = int(z) - 16;
        return dx * dx + dy * dy + dz * dz < 15 * 15 ? int32_t(120 + hash3(x, y, z, 3) % 136) : 0;
    });
}

// A 2048-voxel needle seen end on, orthographic, every ray through its whole length at the
// finest step, with termination off: 2,097,152 samples a ray, ~3.4e10 for the 128 x 128 image
// (minutes); stopping within a ray per lane per worker costs a fraction of a second.
struct Needle {
    Volume volume = make_volume(HSO_VOXEL_UINT8, 2048, 1, 1, [](uint32_t x, uint32_t, uint32_t) { return int32_t(100 + x % 100); });
    hso_render_desc rd(hso_accelerator accel) const {
        hso_render_desc d{};
        const double eye[3] = {-10.0, 0.0, 0.0}, target[3] = {0.0, 0.0, 0.0}, up[3] = {0.0, 1.0, 0.0};
        d.camera = look(true, eye, target, up, 0.9);  // the 1 x 1 face fills the image
        d.accelerator = accel;
        d.step = 1.0f / 1024.0f;
        d.termination_opacity = 1.0f;
        std::memcpy(d.background, kBackground, sizeof kBackground);
        return d;
    }
};

const hso_accelerator kAccelerators[] = {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED,
                                         HSO_ACCEL_DISTANCE_MAP};

}  // namespace

TEST_CASE("max_samples: the whole render's samples decide, for every accelerator and worker count") {
    const Volume v = noise_ball();
    for (uint32_t workers : {1u, 2u, 3u}) {
        Engine e(engine_desc(v, workers, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, ramp_table(100, 255, 0.04f));
        for (hso_accelerator accel : kAccelerators) {
            CAPTURE(workers);
            CAPTURE(int(accel));
            hso_render_desc rd = scene(v, accel);
            const Result full = render(e, rd, 128, 112);
            REQUIRE(full.status == HSO_OK);
            // Enough samples that workers publish to the shared total several times mid-render.
            REQUIRE(full.stats.samples > 4 * 65536);
            rd.max_samples = full.stats.samples;  // exactly enough
            const Result enough = render(e, rd, 128, 112);
            CHECK(enough.status == HSO_OK);
            CHECK(same_bits(enough.pixels, full.pixels));
            CHECK(same_counters(enough.stats, full.stats));
            for (uint64_t limit : {full.stats.samples - 1, full.stats.samples / 2, uint64_t(1)}) {
                CAPTURE(limit);
                rd.max_samples = limit;
                const Result over = render(e, rd, 128, 112);
                CHECK(over.status == HSO_ERROR_WORK_LIMIT);
                check_stopped(over);
            }
            // A stopped render leaves the engine as it was: the next one is the same image.
            rd.max_samples = 0;
            const Result again = render(e, rd, 128, 112);
            CHECK(again.status == HSO_OK);
            CHECK(same_bits(again.pixels, full.pixels));
        }
    }
}

TEST_CASE("a cancel flag set before the call stops the render before any ray; clearing it renders again") {
    const Volume v = noise_ball();
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(100, 255, 0.04f));
    for (hso_accelerator accel : kAccelerators) {
        CAPTURE(int(accel));
        hso_render_desc rd = scene(v, accel);
        const Result full = render(e, rd, 33, 17);
        REQUIRE(full.status == HSO_OK);
        uint32_t flag = 1;
        rd.cancel = &flag;
        const Result cancelled = render(e, rd, 33, 17);
        CHECK(cancelled.status == HSO_ERROR_CANCELLED);
        check_stopped(cancelled);
        flag = 0;
        const Result clear = render(e, rd, 33, 17);
        CHECK(clear.status == HSO_OK);
        CHECK(same_bits(clear.pixels, full.pixels));
        // A flag set before the call wins over a budget: no sample was taken, so none was over.
        flag = 1;
        rd.max_samples = 1;
        CHECK(render(e, rd, 33, 17).status == HSO_ERROR_CANCELLED);
    }
}

TEST_CASE("a render far too long to finish stops: at its sample budget, and when another thread cancels it") {
    const Needle needle;
    Engine e(engine_desc(needle.volume, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(100, 255, 0.01f));
    for (hso_accelerator accel : kAccelerators) {
        CAPTURE(int(accel));
        hso_render_desc rd = needle.rd(accel);
        {  // one ray of the needle: its samples, for the budget below
            const Result one = render(e, rd, 1, 1);
            REQUIRE(one.status == HSO_OK);
            REQUIRE(one.stats.samples > 2000000);
            rd.max_samples = 4 * one.stats.samples;
            const Result over = render(e, rd, 128, 128);
            CHECK(over.status == HSO_ERROR_WORK_LIMIT);
            check_stopped(over);
            rd.max_samples = 0;
        }
        std::atomic<uint32_t> flag{0};
        static_assert(sizeof flag == sizeof(uint32_t), "the flag is a uint32_t the engine reads atomically");
        rd.cancel = reinterpret_cast<const uint32_t *>(&flag);
        std::atomic<bool> started{false};
        Result cancelled;
        std::thread renderer([&] {
            started = true;
            cancelled = render(e, rd, 128, 128);
        });
        while (!started) std::this_thread::yield();
        flag.store(1);
        renderer.join();
        CHECK(cancelled.status == HSO_ERROR_CANCELLED);
        check_stopped(cancelled);
    }
}
