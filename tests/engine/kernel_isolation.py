#!/usr/bin/env python3
"""Checks that the AVX2 and AVX-512 code of libhso.a stays inside its kernel objects.

The library runs on any x86-64 and picks a kernel from CPUID at engine creation, so only
kernel_avx2.cpp.o and kernel_avx512.cpp.o may hold AVX instructions. Two ways that breaks:

  (a) an AVX instruction in any other object (a flag leaked to another file, an intrinsic in
      shared code): every CPU runs that code, so one without AVX dies of SIGILL. Checked with
      objdump -d: no instruction outside the kernels names %ymm, %zmm or a mask register
      %k0-%k7, nor has a VEX/EVEX mnemonic (v...: AVX's encodings, which baseline code never
      needs);
  (b) a function the kernels define under a name another object also defines (an inline helper
      that is not forced inline, a template instantiated with the same arguments): the linker
      keeps one copy of such a weak symbol for all callers, possibly the AVX-512 one for the
      scalar kernel (engine/src/base/compiler.h). Checked with nm --defined-only: no function symbol
      (T, t, W, w) of a kernel object is defined in any other object of the archive, the other
      kernel included.

usage: kernel_isolation.py OBJDUMP NM LIBRARY [LEVEL ...]   (exit 0: isolated, 1: not, 2: tool error)
LEVELs: the SIMD kernels the build compiled (HSO_SIMD_LEVELS: avx2, avx512); each must be in the
archive, and no other kernel may be.
"""
import re
import subprocess
import sys

ALL_KERNELS = ("kernel_avx2.cpp.o", "kernel_avx512.cpp.o")
WIDE_REGISTER = re.compile(r"%(?:[yz]mm[0-9]+|k[0-7])\b")
MEMBER = re.compile(r"^(\S+):\s+file format")          # objdump: "api.cpp.o:     file format elf64-x86-64"
FUNCTION = re.compile(r"^[0-9a-f]+ <(.+)>:$")          # objdump: "0000000000000000 <hso_render>:"
INSTRUCTION = re.compile(r"^\s+[0-9a-f]+:\t(.*)$")      # objdump --no-show-raw-insn: "  1c:\tvmovups ..."
NM_MEMBER = re.compile(r"^(\S+\.o):$")
NM_SYMBOL = re.compile(r"^[0-9a-fA-F]*\s+([A-Za-z])\s+(\S+)$")
FUNCTION_TYPES = set("TtWw")


def run(command):
    try:
        return subprocess.run(command, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as error:
        print(f"kernel_isolation: {' '.join(command)} failed: {error}", file=sys.stderr)
        sys.exit(2)


def avx_outside_kernels(objdump, library, kernels):
    """{object: [(function, instruction), ...]} for AVX instructions outside the kernels."""
    found, member, function = {}, None, None
    members = set()
    for line in run([objdump, "-d", "--no-show-raw-insn", library]).splitlines():
        m = MEMBER.match(line)
        if m:
            member, function = m.group(1), None
            members.add(member)
            continue
        m = FUNCTION.match(line)
        if m:
            function = m.group(1)
            continue
        m = INSTRUCTION.match(line)
        if not m or member in kernels:
            continue
        instruction = m.group(1).strip()
        mnemonic = instruction.split(None, 1)[0] if instruction else ""
        if WIDE_REGISTER.search(instruction) or mnemonic.startswith("v"):
            found.setdefault(member, []).append((function, instruction))
    return found, members


def defined_symbols(nm, library):
    """{object: {name: type}} of the archive's defined symbols."""
    symbols, member = {}, None
    for line in run([nm, "--defined-only", library]).splitlines():
        m = NM_MEMBER.match(line)
        if m:
            member = m.group(1)
            symbols.setdefault(member, {})
            continue
        m = NM_SYMBOL.match(line)
        if m and member:
            symbols[member][m.group(2)] = m.group(1)
    return symbols


def main():
    if len(sys.argv) < 4 or any(f"kernel_{level}.cpp.o" not in ALL_KERNELS for level in sys.argv[4:]):
        print(__doc__, file=sys.stderr)
        return 2
    objdump, nm, library = sys.argv[1:4]
    kernels = tuple(f"kernel_{level}.cpp.o" for level in sys.argv[4:])
    failures = 0

    avx, members = avx_outside_kernels(objdump, library, kernels)
    missing = [k for k in kernels if k not in members]
    if missing:
        print(f"FAIL: {library} has no {', '.join(missing)}, a kernel the build lists")
        failures += 1
    extra = [k for k in ALL_KERNELS if k in members and k not in kernels]
    if extra:
        print(f"FAIL: {library} has {', '.join(extra)}, a kernel the build does not list")
        failures += 1
    for member, hits in sorted(avx.items()):
        failures += 1
        print(f"FAIL (a): {member} holds {len(hits)} AVX instruction(s) outside the kernels, e.g.:")
        for function, instruction in hits[:5]:
            print(f"    in {function}: {instruction}")
    checked = sorted(members - set(kernels))
    print(f"(a) {len(checked)} objects outside the kernels checked for %ymm/%zmm/%k and VEX/EVEX instructions")

    symbols = defined_symbols(nm, library)
    for kernel in kernels:
        functions = {name for name, kind in symbols.get(kernel, {}).items() if kind in FUNCTION_TYPES}
        for other, defined in sorted(symbols.items()):
            if other == kernel:
                continue
            shared = sorted(functions & set(defined))
            if shared:
                failures += 1
                print(f"FAIL (b): {kernel} and {other} both define {len(shared)} symbol(s), e.g.:")
                for name in shared[:5]:
                    print(f"    {name} ({symbols[kernel][name]} in {kernel}, {defined[name]} in {other})")
        print(f"(b) {len(functions)} function symbols of {kernel} checked against {len(symbols) - 1} other objects")

    print("kernel isolation: " + ("FAILED" if failures else "ok"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
