"""unittest.main for the Python tests, with ctest's skip: a test that cannot run for want of its
data calls skip_for_missing_data, and when every test passed but such a one was skipped the
script exits 77 (SKIP_RETURN_CODE in tests/CMakeLists.txt), so ctest reports a skip, not a pass."""
import sys
import unittest

_missing = []


def skip_for_missing_data(case, why):
    _missing.append(why)
    case.skipTest(why)


def main():
    result = unittest.main(argv=sys.argv[:1], verbosity=1, exit=False).result
    if not result.wasSuccessful():
        sys.exit(1)
    if _missing:
        print(f"skipped (exit 77): {_missing[0]}")
        sys.exit(77)
    sys.exit(0)
