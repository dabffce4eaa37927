#!/usr/bin/env python3
"""The hso-view pictures of docs/VIEWER.md and the README: the page driven in headless chromium
(as tests/tools/view/view_browser_test.py drives it) and photographed.

usage: /usr/bin/python3 docs/images/view_screenshots.py BUILD_DIR   (from the checkout; needs
chromium, chromium-driver, python3-selenium and NumPy, and ../shared/data)

cthead is raw: it has no patient frame. A detached NRRD header made in a scratch directory
gives it one, to show the anatomical views, the orientation cube and the slice panes as they
are for a file that has one: z runs from the top of the head down and the face looks towards
-y (as the data lie), so z is inferior and y posterior; x is then taken as the patient's right
(the raw file cannot say which side is which; this keeps the frame right-handed)."""
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "view"))
from view_browser_test import browser  # noqa: E402
from view_server import View  # noqa: E402

DATA = os.path.abspath(os.path.join(here, "..", "..", "..", "shared", "data"))


def wait_idle(driver, finals=0):
    end = time.monotonic() + 300
    while time.monotonic() < end:
        s = driver.execute_script("const v = window.hsoView, p = v && v.parts; return v && v.state === 'idle' && "
                                  "v.finals > arguments[0] && p.slices && p.slices.busy === 0 && v.finals;", finals)
        if s:
            time.sleep(0.2)  # the cursor line's text
            return s
        time.sleep(0.05)
    raise RuntimeError("the page did not settle")


def script(driver, js, *args):
    return driver.execute_script(js, *args)


def set_size(driver, side, finals):
    """Chooses the frame size `side` as the Size menu does; waits for its full frame."""
    script(driver, "const s = document.getElementById('size'); s.value = arguments[0];"
                   "s.dispatchEvent(new Event('change'));", side)
    return wait_idle(driver, finals)


def views_shot(driver, out):
    driver.find_element("id", "views").screenshot(out)
    print(out)


def page_shot(driver, out, width=1440):
    """The whole page at `width` CSS pixels, as tall as its content."""
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": 1000, "deviceScaleFactor": 1, "mobile": False})
    time.sleep(0.3)
    height = script(driver, "return Math.ceil(document.querySelector('main').getBoundingClientRect().bottom);")
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    time.sleep(0.3)
    driver.save_screenshot(out)
    driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    print(out)


def main():
    build = os.path.abspath(sys.argv[1])
    hso_view = os.path.join(build, "tools", "hso-view")
    with tempfile.TemporaryDirectory() as tmp:
        cthead = os.path.join(tmp, "cthead.nhdr")
        with open(cthead, "w") as f:
            f.write("NRRD0004\ntype: uint16\nendian: little\ndimension: 3\nsizes: 256 256 113\n"
                    "space: left-posterior-superior\nspace directions: (-1,0,0) (0,1,0) (0,0,-2)\n"
                    "space origin: (0,0,0)\nencoding: gzip\n"
                    f"data file: {os.path.join(DATA, 'cthead_256x256x113_uint16.raw.gz')}\n")
        driver = browser(tmp)
        driver.set_window_size(1440, 1000)
        try:
            # The whole page: cthead's bone, shaded, from the front and a little to the left.
            with View(hso_view, cthead, "--tf", "cthead-bone") as v:
                driver.get(v.url)
                n = wait_idle(driver)
                script(driver, "document.getElementById('shade').click();"
                               "Object.assign(window.hsoView.view, {base: 'anterior', az: -30, el: 10});"
                               "window.hsoView.parts.slices.setCursor([128, 150, 60]);")
                script(driver, "document.getElementById('step').dispatchEvent(new Event('change'));")
                n = wait_idle(driver, n)
                page_shot(driver, os.path.join(here, "hso-view.png"))
                # The anterior button, the cube and the slice panes at 384.
                n = set_size(driver, "384", n)
                driver.find_element("id", "view-anterior").click()
                n = wait_idle(driver, n)
                views_shot(driver, os.path.join(here, "hso-view-anterior.png"))
                # A clip plane facing the viewer from the left, half way in.
                driver.find_element("id", "view-left").click()
                n = wait_idle(driver, n)
                driver.find_element("id", "clip-facing").click()
                n = wait_idle(driver, n)
                views_shot(driver, os.path.join(here, "hso-view-clip.png"))
            # MIP of the aneurism, grey over the window.
            with View(hso_view, os.path.join(DATA, "aneurism_256x256x256_uint8.raw.gz")) as v:
                driver.get(v.url)
                n = wait_idle(driver)
                n = set_size(driver, "384", n)
                driver.find_element("css selector", "input[name=mode][value=mip]").click()
                n = wait_idle(driver, n)
                views_shot(driver, os.path.join(here, "hso-view-mip.png"))
            # A label map (cthead_labels.py's, with its Slicer table), the skin hidden.
            labels = os.path.join(tmp, "cthead-labels.nii.gz")
            subprocess.run(["/usr/bin/python3", os.path.join(here, "cthead_labels.py"),
                            os.path.join(DATA, "cthead_256x256x113_uint16.raw.gz"), labels], check=True,
                           stdout=subprocess.DEVNULL)
            with View(hso_view, labels, "--labels", os.path.join(here, "cthead-labels.ctbl")) as v:
                driver.get(v.url)
                n = wait_idle(driver)
                script(driver, "document.getElementById('shade').click();"
                               "Object.assign(window.hsoView.view, {az: 200, el: 165});"
                               "document.querySelector(\"#label-list input[data-label='1']\").click();")
                n = wait_idle(driver, n)
                page_shot(driver, os.path.join(here, "hso-view-labels.png"), width=1100)
        finally:
            driver.quit()


if __name__ == "__main__":
    main()
