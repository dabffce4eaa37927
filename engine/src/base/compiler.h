// HSO_INLINE, the compiler attribute the engine's hot code relies on, and HSO_NOINLINE.
#pragma once

// Hot helpers are forced inline: as calls they cost more than they compute. It matters for
// correctness too: the kernels are compiled once per instruction set (kernel_*.cpp), and a
// helper that every kernel inlines is never emitted out of line, so the linker can never pick
// an AVX-512 copy of it for the scalar kernel (kernel_isolation_test checks the objects).
#define HSO_INLINE inline __attribute__((always_inline))

// A cold path kept out of line so its copies do not swell every caller. Only for templates
// on the kernel's lane type (L), whose instances are named per instruction set, so no two
// objects define the same one.
#define HSO_NOINLINE __attribute__((noinline))
