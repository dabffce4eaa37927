// The tally of the hard cases: how many scenes and renders each category ran (hard_case_check.h
// counts them). doctest runs test cases in file-name order (--order-by=file, its default), and
// this file's name sorts after every other hard-case file's, so the tally sees them all.
#include <doctest/doctest.h>

#include <cstdint>

#include "hard_case_check.h"

using namespace hso_hard;

TEST_CASE("tally of the hard cases run") {
    uint64_t scenes = 0, renders = 0;
    for (const auto &kv : tally().scenes) {
        scenes += kv.second;
        renders += tally().renders[kv.first];
        MESSAGE(kv.first << ": " << kv.second << " scenes, " << tally().renders[kv.first] << " renders");
    }
    MESSAGE("total: " << scenes << " scenes, " << renders << " renders");
    CHECK(scenes > 0);
}
