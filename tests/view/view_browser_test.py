#!/usr/bin/env python3
"""hso-view in a real browser (issue 13): Debian's chromium, headless, driven by Selenium
through chromedriver. The page loads and shows a full frame; a drag orbits the view (with
reduced preview frames on the way), shift-drag pans, the wheel zooms, a click in the
transfer-function editor adds a point; each changes the image, and the last full frame is the
PNG that the page's own hso-render command writes, byte for byte. Skips (77) without chromium,
chromedriver or python3-selenium.

usage: view_browser_test.py HSO_VIEW HSO_RENDER DATA_DIR [--screenshot OUT.png]"""
import base64
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_server import View, render_with_hso_render  # noqa: E402

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(what)


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    # --no-sandbox: CI runs as root in a container, where chromium's sandbox cannot start.
    for arg in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                "--window-size=1000,900", "--force-device-scale-factor=1"]:
        options.add_argument(arg)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def page_state(driver):
    return driver.execute_script(
        "const v = window.hsoView; return v && {state: v.state, finals: v.finals, previews: v.previews, "
        "view: v.view, error: document.getElementById('error').textContent};")


def wait_final(driver, after, seconds=120):
    """Waits until the page shows full frame number `after` + 1 or more and is idle."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        s = page_state(driver)
        if s and s["state"] == "error":
            raise AssertionError("the page shows an error: " + s["error"])
        if s and s["state"] == "idle" and s["finals"] > after:
            return s
        time.sleep(0.05)
    raise AssertionError(f"no new full frame within {seconds} s: {page_state(driver)}")


def last_final(driver):
    """(query, transfer-function text, PNG bytes) of the full frame on screen."""
    data = driver.execute_async_script("""
        const done = arguments[arguments.length - 1], f = window.hsoView.lastFinal;
        const reader = new FileReader();
        reader.onload = () => done({query: f.query, tf: f.tfText, png: reader.result.split(',')[1]});
        reader.readAsDataURL(f.blob);""")
    return data["query"], data["tf"], base64.b64decode(data["png"])


def main():
    args = sys.argv[1:]
    screenshot = None
    if "--screenshot" in args:
        screenshot = os.path.abspath(args[args.index("--screenshot") + 1])
        del args[args.index("--screenshot"):args.index("--screenshot") + 2]
    hso_view, hso_render, data = (os.path.abspath(a) for a in args[:3])
    try:
        import selenium  # noqa: F401
    except ImportError:
        print("SKIP: python3-selenium is not installed (apt-get install python3-selenium)")
        return 77
    for tool in (CHROMIUM, CHROMEDRIVER):
        if not shutil.which(tool):
            print(f"SKIP: {tool} is missing (apt-get install chromium chromium-driver)")
            return 77
    volume = os.path.join(data, os.environ.get("HSO_VIEW_VOLUME", "tooth_103x94x161_uint8.raw.gz"))
    if not os.path.exists(volume):
        print(f"SKIP: {volume} is missing")
        return 77

    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    with View(hso_view, volume) as v, tempfile.TemporaryDirectory() as tmp:
        driver = browser()
        try:
            driver.set_script_timeout(60)
            driver.get(v.url)
            s = wait_final(driver, 0)
            check("the page loads and shows a full frame", s["finals"] == 1 and s["error"] == "", str(s))
            _, tf0, png0 = last_final(driver)
            frame = driver.find_element(By.ID, "frame")
            check("the frame is the chosen size", frame.size["width"] == 512 and frame.size["height"] == 512,
                  str(frame.size))

            # Drag to orbit: 60 px right in steps, so previews are asked for on the way.
            chain = ActionChains(driver).move_to_element(frame).click_and_hold()
            for _ in range(12):
                chain.move_by_offset(5, 0).pause(0.05)
            chain.release().perform()
            s = wait_final(driver, 1)
            _, _, png1 = last_final(driver)
            check("a drag orbits the view", abs(s["view"]["az"] - (-24.0)) < 1e-9 and s["view"]["el"] == 20,
                  str(s["view"]))
            check("previews were shown while dragging", s["previews"] >= 1, str(s))
            check("the dragged view is another image", png1 != png0)

            # Shift-drag pans; the wheel zooms.
            ActionChains(driver).move_to_element(frame).key_down(Keys.SHIFT).click_and_hold() \
                .move_by_offset(0, 32).release().key_up(Keys.SHIFT).perform()
            s = wait_final(driver, s["finals"])
            check("shift-drag pans", s["view"]["panx"] == 0 and abs(s["view"]["pany"] - 32 / 512) < 1e-9,
                  str(s["view"]))
            before = s["view"]["dist"]
            driver.execute_script("""document.getElementById('viewport').dispatchEvent(
                new WheelEvent('wheel', {deltaY: -200, bubbles: true, cancelable: true}));""")
            s = wait_final(driver, s["finals"])
            check("the wheel zooms in", s["view"]["dist"] < before, str(s["view"]))
            _, _, png2 = last_final(driver)

            # A click on an empty spot of the editor adds a point there: more opacity at a
            # scalar the tooth has, so the picture changes.
            editor = driver.find_element(By.ID, "tf-editor")
            w, h = editor.size["width"], editor.size["height"]
            ActionChains(driver).move_to_element_with_offset(editor, int(w * 0.62) - w // 2,
                                                             int(h * 0.15) - h // 2).click().perform()
            s = wait_final(driver, s["finals"])
            query, tf3, png3 = last_final(driver)
            check("a click in the editor adds a control point",
                  len(tf3.strip().splitlines()) == len(tf0.strip().splitlines()) + 1, tf3)
            check("the edited function gives another image", png3 != png2)

            # The page's command for the frame on screen writes the same PNG.
            command = driver.find_element(By.ID, "command").text.strip()
            reference = render_with_hso_render(hso_render, command, tf3, tmp)
            check(f"the last frame equals `{command}` byte for byte", png3 == reference,
                  f"{len(png3)} vs {len(reference)} bytes")
            frame_info = driver.find_element(By.ID, "frame-info").text
            check("the frame time is shown", "render" in frame_info and "ms" in frame_info, frame_info)
            logs = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
            check("the page logged no errors", not logs, str(logs))
            if screenshot:
                driver.save_screenshot(screenshot)
                print(f"     screenshot: {screenshot}")
        finally:
            driver.quit()

    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
