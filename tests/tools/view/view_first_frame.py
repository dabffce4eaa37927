#!/usr/bin/env python3
"""Measures how soon hso-view's page shows a picture (not a test: timings are noisy): loads the
page LOADS times in headless chromium (a new tab each time, nothing cached) and reads, from the
page's own clock (performance.now(), 0 when the navigation began), when the first frame (the
ladder's coarse rung) showed and when the first full frame did; prints each load and the
medians, with the sizes and steps of the ladder.

The page's resource timings of the first and the last load show where the time went.

usage: view_first_frame.py HSO_VIEW VOLUME [--loads N] [hso-view options...]"""
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_browser_test import browser  # noqa: E402
from view_server import View  # noqa: E402


def main():
    args = sys.argv[1:]
    loads = 9
    if "--loads" in args:
        i = args.index("--loads")
        loads = int(args[i + 1])
        del args[i:i + 2]
    hso_view, volume, extra = os.path.abspath(args[0]), os.path.abspath(args[1]), args[2:]
    first, full = [], []
    with View(hso_view, volume, *extra) as v:
        driver = browser("/tmp")
        try:
            driver.execute_cdp_cmd("Network.setCacheDisabled", {"cacheDisabled": True})
            for n in range(loads):
                driver.get(v.url)
                end = time.monotonic() + 300
                while time.monotonic() < end:
                    s = driver.execute_script("const v = window.hsoView; return v && v.fullFrameMs !== null && "
                                              "[v.firstFrameMs, v.fullFrameMs, v.ladder];")
                    if s:
                        break
                    time.sleep(0.02)
                first.append(s[0])
                full.append(s[1])
                print(f"load {n + 1}: first frame {s[0]:.0f} ms, full frame {s[1]:.0f} ms (rungs shown {s[2]})")
                if n in (0, loads - 1):
                    for name, start, end in driver.execute_script(
                            "return [['page (DOM ready)', 0, performance.timing.domContentLoadedEventEnd - "
                            "performance.timing.navigationStart]].concat(performance.getEntriesByType('resource')"
                            ".map((e) => [e.name.replace(location.origin, ''), e.startTime, e.responseEnd]));"):
                        print(f"    {name[:60]:60} {start:7.1f} .. {end:7.1f} ms")
                driver.get("about:blank")
        finally:
            driver.quit()
    print(f"median of {loads} loads: first frame {statistics.median(first):.0f} ms, "
          f"full frame {statistics.median(full):.0f} ms after the page began loading")


if __name__ == "__main__":
    main()
