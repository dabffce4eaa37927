// fit_transfer_function: the table hso-render gives the engine is the function as written,
// evaluated where the volume's values are. A control point far beyond the values must not
// smear the part they use (issue 14), an ordinary function keeps the table it always had, and
// a table that stays too coarse says so.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "common/core/transfer_function_file.h"

using hso_tools::ControlPoint;
using hso_tools::TransferTable;

namespace {

// The engine's lookup (hso.h): position (s - lo) / (hi - lo) * (n - 1), clamped, linear between
// entries. Channel c of the table at scalar s.
double lookup(const TransferTable &t, double s, int c) {
    const size_t n = t.rgba.size() / 4;
    double u = (s - t.lo) / (double(t.hi) - t.lo) * double(n - 1);
    u = u < 0.0 ? 0.0 : (u > double(n - 1) ? double(n - 1) : u);
    const size_t i = size_t(u) < n - 1 ? size_t(u) : n - 2;
    const double f = u - double(i);
    return t.rgba[i * 4 + size_t(c)] * (1.0 - f) + t.rgba[(i + 1) * 4 + size_t(c)] * f;
}

bool any_note_contains(const std::vector<std::string> &notes, const std::string &fragment) {
    for (const std::string &n : notes)
        if (n.find(fragment) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("A control point far beyond a uint8 volume's values does not smear the table") {
    const std::vector<ControlPoint> points =
        hso_tools::parse_transfer_function("0 0 0 0 0\n100 0 0 0 0\n110 1 1 1 1\n1e6 1 1 1 1\n", "far");
    std::vector<std::string> notes;
    const TransferTable t = hso_tools::fit_transfer_function(points, 0, 255, "far", &notes);
    // The function as written: transparent up to 100, a ramp to opaque at 110.
    CHECK(lookup(t, 50, 3) == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(lookup(t, 99, 3) == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(lookup(t, 105, 3) == doctest::Approx(0.5).epsilon(1e-3));
    CHECK(lookup(t, 110, 3) == doctest::Approx(1.0).epsilon(1e-3));
    CHECK(lookup(t, 255, 3) == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(t.lo == 0.0f);
    CHECK(t.hi == 255.0f);
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("sampled over the volume's values 0..255 instead") != std::string::npos);
    // The table over the points' whole range (what the engine got before) has ~244 values per
    // entry: value 50 was a fifth opaque there.
    const TransferTable whole = hso_tools::bake_transfer_function(points);
    CHECK(lookup(whole, 50, 3) > 0.1);
}

TEST_CASE("An ordinary transfer function keeps its table, without a note") {
    const std::vector<ControlPoint> points =
        hso_tools::parse_transfer_function("0 0 0 0 0\n32 0 0 0 0\n255 1 1 1 0.3\n", "ramp");
    std::vector<std::string> notes;
    const TransferTable t = hso_tools::fit_transfer_function(points, 3, 200, "ramp", &notes);
    const TransferTable plain = hso_tools::bake_transfer_function(points);
    CHECK(notes.empty());
    CHECK(t.lo == plain.lo);
    CHECK(t.hi == plain.hi);
    CHECK(t.rgba == plain.rgba);
    // CT in Hounsfield units over an int16 volume: entries one value apart are fine.
    const std::vector<ControlPoint> ct =
        hso_tools::parse_transfer_function("-1024 0 0 0 0\n200 0 0 0 0\n201 1 1 1 1\n3071 1 1 1 1\n", "ct");
    CHECK(hso_tools::fit_transfer_function(ct, -1024, 3071, "ct", &notes).rgba == hso_tools::bake_transfer_function(ct).rgba);
    CHECK(notes.empty());
}

TEST_CASE("A table still too coarse over the volume's values gets a note") {
    // A one-value step in a uint16 volume that uses its whole range: 16 values per entry.
    const std::vector<ControlPoint> points =
        hso_tools::parse_transfer_function("0 0 0 0 0\n1000 0 0 0 0\n1001 1 1 1 1\n65535 1 1 1 1\n", "step");
    std::vector<std::string> notes;
    hso_tools::fit_transfer_function(points, 0, 65535, "step", &notes);
    REQUIRE(notes.size() == 1);
    CHECK(any_note_contains(notes, "its change at 1000 (1 wide) is smoothed over about"));
    // Values that do not reach the step: nothing to smooth, no note.
    notes.clear();
    hso_tools::fit_transfer_function(points, 2000, 65535, "step", &notes);
    CHECK(notes.empty());
}

TEST_CASE("A volume of one value, or values outside the points, gets the function's value there") {
    const std::vector<ControlPoint> points =
        hso_tools::parse_transfer_function("0 0 0 0 0\n100 0 0 0 0\n110 1 1 1 1\n1e6 1 1 1 1\n", "far");
    std::vector<std::string> notes;
    const TransferTable one = hso_tools::fit_transfer_function(points, 105, 105, "far", &notes);
    CHECK(one.hi - one.lo == doctest::Approx(1.0));
    CHECK(lookup(one, 105, 3) == doctest::Approx(0.5).epsilon(1e-3));
    const TransferTable below = hso_tools::fit_transfer_function(points, -50, -10, "far", &notes);
    CHECK(lookup(below, -30, 3) == 0.0);
    const TransferTable above = hso_tools::fit_transfer_function(points, 2e6, 3e6, "far", &notes);
    CHECK(lookup(above, 2.5e6, 3) == 1.0);
}
