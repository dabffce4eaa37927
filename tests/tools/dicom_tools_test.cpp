// DICOM past the reader itself: the hso-dicom-reader helper process GDCM runs in
// (tools/common/core/dicom_child.h), DICOM slices given as an OpenImageIO slice pattern, and
// hso-info and hso-render ($HSO_INFO, $HSO_RENDER) on a directory dicom_fixtures.h writes.
// Named to sort after dicom_read_test.cpp and dicom_refusals_test.cpp: doctest runs the files in
// name order, and hso-info and hso-render must not be among the children whose largest resident
// size the size-claims case measures.
#include <doctest/doctest.h>
#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/gdcm/dicom_reader.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_formats.h"
#include "dicom_fixtures.h"
#include "formats/format_fixtures.h"
#include "support/data_skip.h"

using namespace hso_test;
using namespace dicom_fixtures;
using hso_tools::VolumeFile;

namespace {

// Descriptors open in this process (the listing's own included, the same each time).
size_t open_fds() {
    size_t n = 0;
    if (DIR *d = opendir("/proc/self/fd")) {
        while (readdir(d)) ++n;
        closedir(d);
    }
    return n;
}

struct StopReading : std::runtime_error {
    StopReading() : std::runtime_error("stop") {}
};

}  // namespace

// GDCM runs in hso-dicom-reader (tools/common/core/dicom_child.h), started per load: the
// options reach it, progress comes back, an exception from the progress callback kills and
// reaps it, nothing is left behind, and without the helper the message says what is missing.
TEST_CASE("the reader's helper process: options, progress, no zombie or descriptor left, found or named") {
    TempDir dir;
    write_ct_series(dir);
    hso_tools::enable_dicom();
    const size_t fds_before = open_fds();

    hso_tools::VolumeOverrides o;
    o.has_spacing = true;
    o.spacing[0] = 0.1f, o.spacing[1] = 3.3f, o.spacing[2] = 7.77f;
    const VolumeFile v = hso_tools::load_volume(dir.dir(), o);
    CHECK(v.spacing[0] == 0.1f);  // exactly: the overrides are passed as hexadecimal floats
    CHECK(v.spacing[1] == 3.3f);
    CHECK(v.spacing[2] == 7.77f);
    o.has_dims = true;
    o.dims[0] = o.dims[1] = o.dims[2] = 4;
    bool usage = false;
    try {
        hso_tools::load_volume(dir.dir(), o);
    } catch (const hso_tools::UsageError &e) {
        usage = contains(e.what(), "--dims and --type are for headerless raw files");
    }
    CHECK(usage);

    std::vector<double> seen;
    hso_tools::load_volume(
        dir.dir(), hso_tools::VolumeOverrides{},
        [](double f, void *user) { static_cast<std::vector<double> *>(user)->push_back(f); }, &seen);
    REQUIRE(!seen.empty());
    CHECK(seen.back() == doctest::Approx(1.0));
    CHECK_THROWS_AS(hso_tools::load_volume(dir.dir(), hso_tools::VolumeOverrides{},
                                           [](double, void *) { throw StopReading(); }, nullptr),
                    StopReading);

    // Every helper was reaped (this process has no child left) and no descriptor leaked.
    errno = 0;
    const pid_t left = ::waitpid(-1, nullptr, WNOHANG);
    const int wait_errno = errno;  // before a CHECK's reporting changes it
    CHECK(left == -1);
    CHECK(wait_errno == ECHILD);
    CHECK(open_fds() == fds_before);

    const char *env = std::getenv("HSO_DICOM_READER");
    const std::string saved = env ? env : "";
    ::setenv("HSO_DICOM_READER", "/nonexistent/hso-dicom-reader", 1);
    CHECK(contains(load_error(dir.dir()), "HSO_DICOM_READER=/nonexistent/hso-dicom-reader is not an executable file"));
    ::unsetenv("HSO_DICOM_READER");
    // Not beside this test executable (tests/), so only an installed one is found.
    const std::string e = load_error(dir.dir());
    if (env) ::setenv("HSO_DICOM_READER", saved.c_str(), 1);
    if (e != "(no error)") {
        CHECK(contains(e, "cannot find hso-dicom-reader (the DICOM reader's helper) next to "));
        CHECK(contains(e, "; reinstall hso"));
    }
}

TEST_CASE("DICOM slices through the OpenImageIO slice pattern are refused, with or without the reader") {
    TempDir dir;
    for (int z = 0; z < 2; ++z) {
        Spec s = ct_slice(z);
        write_dicom(dir.path("IM" + std::to_string(z) + ".dcm"), s);
    }
    const std::string pattern = dir.path("IM%d.dcm");
    CHECK(hso_tools::detect_volume_format(pattern) == "slices");
    CHECK(contains(load_error(pattern), "a DICOM file; DICOM slices are not read as images"));
    CHECK(contains(load_error(pattern), "give the directory"));
    // A build without GDCM: the directory and the pattern both say how to get the reader.
    hso_tools::enable_slice_stacks();
    hso_tools::set_dicom_loader(nullptr);
    hso_tools::VolumeOverrides o;
    for (const std::string &p : {pattern, dir.dir(), dir.path("IM0.dcm")}) {
        CAPTURE(p);
        std::string e;
        try {
            hso_tools::load_volume(p, o);
        } catch (const hso_tools::ToolError &err) {
            e = err.what();
        }
        CHECK(contains(e, "this build has no DICOM reader: install libgdcm-dev and rebuild"));
    }
    hso_tools::enable_dicom();
}

namespace {

// Runs a command line; returns its exit status and puts stdout+stderr into *out.
int run(const std::string &command, std::string *out) {
    const std::string log = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/hso_dicom_cli_" +
                            std::to_string(::getpid()) + ".log";
    const int status = std::system((command + " > " + log + " 2>&1").c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
    std::remove(log.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("hso-info lists and picks series, hso-render renders a DICOM directory") {
    const char *info = std::getenv("HSO_INFO");
    const char *render = std::getenv("HSO_RENDER");
    if (!info || !render) {
        hso_test::skip_for_missing_data("HSO_INFO / HSO_RENDER not set; the command-line part is skipped");
        return;
    }
    TempDir dir;
    write_ct_series(dir, "ct");
    std::string out;
    REQUIRE(run(std::string(info) + " " + dir.path("ct"), &out) == 0);
    CHECK(contains(out, "16 x 8 x 6"));
    CHECK(contains(out, "int16"));
    CHECK(contains(out, "orientation from the DICOM ImageOrientationPatient and ImagePositionPatient (patient LPS)"));
    REQUIRE(run(std::string(render) + " " + dir.path("ct") + " --size 32x32 -o " + dir.path("ct.png"), &out) == 0);
    struct stat st;
    CHECK(::stat(dir.path("ct.png").c_str(), &st) == 0);
    CHECK(st.st_size > 0);

    write_second_series(dir.path("ct/other"), "1.2.826.0.1.3680043.9.7777.200", "1.2.826.0.1.3680043.9.7777.6.");
    CHECK(run(std::string(info) + " " + dir.path("ct"), &out) != 0);
    CHECK(contains(out, "2 DICOM series"));
    REQUIRE(run(std::string(info) + " " + dir.path("ct") + " --series 2", &out) == 0);
    CHECK(contains(out, "16 x 8 x 2"));
    REQUIRE(run(std::string(render) + " " + dir.path("ct") + " --series 1.2.826.0.1.3680043.9.7777.100 --size 32x32 -o " +
                    dir.path("ct1.png"),
                &out) == 0);
    CHECK(run(std::string(render) + " " + dir.path("ct/IM%d.dcm") + " --size 32x32 -o " + dir.path("p.png"), &out) != 0);
    CHECK(contains(out, "DICOM slices are not read as images"));
}
