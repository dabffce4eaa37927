// The doctest main of the suites that need no SIMD level (support/simd_level_main.cpp is the
// other): exits 77 ("skipped" to ctest) when every case passed but one had to skip for want of
// its data (support/data_skip.h).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "support/data_skip.h"

int main(int argc, char **argv) {
    doctest::Context context(argc, argv);
    const int status = context.run();
    return hso_test::exit_status(context, status);
}
