// What one 16-lane 32-bit gather costs on this machine, never built by CMake: a stream of
// independent gathers at random byte offsets in a buffer of KiB, with `active` of the 16 lanes
// enabled by the mask (the rest masked off), in ns per gather (throughput: no gather waits on
// another). It answers whether the lane traversal would gain by issuing gathers for fewer lanes.
//
//   g++ -O2 -mavx512f tools/policy_study/gather_cost.cpp -o /tmp/gather_cost
//   for kib in 16 4096; do for a in 16 8 2 0; do chrt -f 50 /tmp/gather_cost $kib $a; done; done
#include <immintrin.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: gather_cost KIB ACTIVE_LANES\n");
        return 2;
    }
    const size_t bytes = size_t(std::atol(argv[1])) * 1024;
    const int active = std::atoi(argv[2]);
    if (bytes < 64 || active < 0 || active > 16) {
        std::fprintf(stderr, "KIB must be at least 1 and ACTIVE_LANES 0..16\n");
        return 2;
    }
    std::vector<unsigned char> buffer(bytes + 4, 1);
    constexpr int kOffsets = 4096, kRounds = 2000;
    std::vector<int> offsets(size_t(kOffsets) * 16);
    unsigned seed = 1;
    for (int &o : offsets) {
        seed = seed * 1103515245u + 12345u;
        o = int((seed >> 4) % bytes);
    }
    const __mmask16 mask = __mmask16((1u << active) - 1);
    __m512i sum = _mm512_setzero_si512();
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < kRounds; ++r)
        for (int i = 0; i < kOffsets; ++i) {
            const __m512i at = _mm512_loadu_si512(&offsets[size_t(i) * 16]);
            sum = _mm512_add_epi32(sum, _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), mask, at, buffer.data(), 1));
        }
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(kRounds) * kOffsets);
    alignas(64) int lanes[16];
    _mm512_store_si512(lanes, sum);
    int checksum = 0;
    for (int v : lanes) checksum ^= v;
    std::printf("%zu KiB, %2d of 16 lanes: %.2f ns per gather (checksum %d)\n", bytes / 1024, active, ns, checksum & 1);
    return 0;
}
