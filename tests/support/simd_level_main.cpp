// The doctest main of every suite that creates engines through test_support: before any test
// runs, it reads HSO_TEST_SIMD (a bad value ends the program there, with a message) and, when
// the level it names is one this CPU lacks, exits with 77, which ctest reports as a skip
// (SKIP_RETURN_CODE 77 in tests/CMakeLists.txt), not as a pass or a failure. So does a run in
// which every case passed but one had to skip for want of its data (support/data_skip.h).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>

#include "support/data_skip.h"
#include "support/test_support.h"

int main(int argc, char **argv) {
    const hso_simd level = hso_test::test_simd_level();
    if (!hso_test::simd_level_available(level)) {
        std::printf("skipped: this CPU lacks %s\n", hso_test::simd_level_name(level));
        return 77;
    }
    std::printf("simd level: %s (HSO_TEST_SIMD)%s\n", hso_test::simd_level_name(level),
                hso_test::reduced_scope() ? ", reduced scene sweep (HSO_TEST_SCOPE)" : "");
    doctest::Context context(argc, argv);
    const int status = context.run();
    return hso_test::exit_status(context, status);
}
