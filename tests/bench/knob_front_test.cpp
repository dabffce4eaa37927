// hso-bench's knobs section: the plain step reaching a target RMSE, interpolated log-linearly
// (log RMSE and log time linear in log step) between the measured steps around it. Arithmetic
// only, nothing is rendered or timed.
#include <doctest/doctest.h>

#include <cmath>

#include "hso_bench/knob_front.h"

using hso_bench::FrontPoint;
using hso_bench::plain_step_reaching;
using hso_bench::StepMatch;

namespace {

// RMSE = 0.01 * step (first order), time = 100 / step: a power law, which log-linear
// interpolation reproduces exactly between any two points.
std::vector<FrontPoint> power_law() {
    std::vector<FrontPoint> f;
    for (double s : {0.25, 2.0, 0.5, 1.0}) f.push_back({s, 0.01 * s, 100 / s});   // any order
    return f;
}

}  // namespace

TEST_CASE("between two steps: exact for a power law") {
    const StepMatch m = plain_step_reaching(power_law(), 0.01 * 0.7);
    REQUIRE(m.kind == StepMatch::Interpolated);
    CHECK(m.step == doctest::Approx(0.7));
    CHECK(m.ms == doctest::Approx(100 / 0.7));
}

TEST_CASE("log-linear, not linear: the geometric middle of 2 and 1") {
    std::vector<FrontPoint> f{{2, 0.04, 10}, {1, 0.01, 40}};
    const StepMatch m = plain_step_reaching(f, 0.02);   // geometric mean of 0.04 and 0.01
    REQUIRE(m.kind == StepMatch::Interpolated);
    CHECK(m.step == doctest::Approx(std::sqrt(2.0)));
    CHECK(m.ms == doctest::Approx(20));
}

TEST_CASE("a measured point is hit exactly") {
    const StepMatch m = plain_step_reaching(power_law(), 0.005);
    REQUIRE(m.kind == StepMatch::Interpolated);
    CHECK(m.step == doctest::Approx(0.5));
    CHECK(m.ms == doctest::Approx(200));
}

TEST_CASE("outside the measured steps: no extrapolation") {
    const StepMatch fine = plain_step_reaching(power_law(), 0.001);
    CHECK(fine.kind == StepMatch::BeyondFinest);
    CHECK(fine.step == 0.25);
    CHECK(fine.ms == 400);
    const StepMatch coarse = plain_step_reaching(power_law(), 0.05);
    CHECK(coarse.kind == StepMatch::AtCoarsest);
    CHECK(coarse.step == 2);
    CHECK(coarse.ms == 50);
}

TEST_CASE("not monotonic: the first crossing from the coarse end") {
    std::vector<FrontPoint> f{{2, 0.04, 10}, {1, 0.01, 20}, {0.5, 0.03, 40}, {0.25, 0.005, 80}};
    const StepMatch m = plain_step_reaching(f, 0.02);
    REQUIRE(m.kind == StepMatch::Interpolated);
    CHECK(m.step > 1);
    CHECK(m.step < 2);
}

TEST_CASE("unusable points are left out") {
    std::vector<FrontPoint> f{{2, 0.0, 10}, {1, NAN, 20}, {0.5, 0.01, -1}};
    CHECK(plain_step_reaching(f, 0.02).kind == StepMatch::NoData);
    CHECK(plain_step_reaching(power_law(), 0).kind == StepMatch::NoData);
}
