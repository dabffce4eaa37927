#!/usr/bin/env python3
"""hso-view in a real browser (issues 13 and 29): Debian's chromium, headless, driven by
Selenium through chromedriver, one browser for three volumes. Each control is used as a user
would and the picture is checked, never a time:

- the tooth with a patient frame (a detached NRRD header over the dataset's file): the first
  frames climb the ladder (coarse, half, full); drag, shift-drag and the wheel; a click in the
  transfer-function editor; window and level as numbers; the presets sorted by the data; MIP
  and MinIP; the anterior button against `hso-render --view anterior` itself; the orientation
  cube's front face; a clip plane that blanks the clipped half, moved by the mouse, set by
  number, flipped; the crop box; shading; the three slice panes and their crosshair; the
  screenshot download; the copied command, run in a shell; every frame checked equals the file
  its hso-render command writes, byte for byte;
- the tooth as stored (no patient frame): the view buttons name index axes and say so;
- a label map with its colour table: the label list, a label hidden, the label opacity, the
  slice colours.

Skips (77) without chromium, chromedriver or python3-selenium.

usage: view_browser_test.py HSO_VIEW HSO_RENDER DATA_DIR [--screenshot OUT.png]"""
import base64
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_fixtures import LABEL_COLOURS, label_map, oriented_tooth, raw_voxel  # noqa: E402
from view_server import View, render_with_hso_render  # noqa: E402

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(what)


def browser(downloads):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    # --no-sandbox: CI runs as root in a container, where chromium's sandbox cannot start.
    for arg in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                "--window-size=1000,900", "--force-device-scale-factor=1"]:
        options.add_argument(arg)
    options.add_experimental_option("prefs", {"download.default_directory": downloads,
                                              "download.prompt_for_download": False})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.execute_cdp_cmd("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
    driver.set_script_timeout(60)
    return driver


STATE = """
const v = window.hsoView, p = v && v.parts;
return v && {state: v.state, finals: v.finals, previews: v.previews, ladder: v.ladder, view: v.view,
  mode: v.mode, error: document.getElementById('error').textContent, first: v.firstFrameMs,
  copied: v.copied, screenshots: v.screenshots, front: p.cube ? p.cube.front : '',
  slices_busy: p.slices ? p.slices.busy : 1, slice_loads: p.slices ? p.slices.loads : 0,
  cursor: p.slices ? p.slices.cursor : null, planes: p.clips ? p.clips.planes : [],
  points: p.editor ? p.editor.points.length : 0};"""


def page_state(driver):
    return driver.execute_script(STATE)


def wait(driver, done, what, seconds=120):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        s = page_state(driver)
        if s and s["state"] == "error":
            raise AssertionError("the page shows an error: " + s["error"])
        if s and done(s):
            return s
        time.sleep(0.02)
    raise AssertionError(f"{what} within {seconds} s: {page_state(driver)}")


def wait_final(driver, after):
    """Until full frame number `after` + 1 (or later) shows, and the slices have arrived."""
    return wait(driver, lambda s: s["state"] == "idle" and s["finals"] > after and s["slices_busy"] == 0,
                f"no new full frame after {after}")


def wait_slices(driver, after):
    return wait(driver, lambda s: s["slices_busy"] == 0 and s["slice_loads"] > after, "no new slice")


def last_final(driver):
    """(query, transfer-function text, PNG bytes) of the full frame on screen."""
    data = driver.execute_async_script("""
        const done = arguments[arguments.length - 1], f = window.hsoView.lastFinal;
        const reader = new FileReader();
        reader.onload = () => done({query: f.query, tf: f.tfText, png: reader.result.split(',')[1]});
        reader.readAsDataURL(f.blob);""")
    return data["query"], data["tf"], base64.b64decode(data["png"])


def pane_images(driver):
    return driver.execute_script(
        "return [...document.querySelectorAll('#slices canvas')].map((c) => c.toDataURL());")


def pane_pixel(driver, pane, x, y):
    return driver.execute_script(
        "const c = document.querySelectorAll('#slices canvas')[arguments[0]];"
        "return [...c.getContext('2d').getImageData(arguments[1], arguments[2], 1, 1).data];", pane, x, y)


def click(driver, element_id):
    driver.find_element("id", element_id).click()


def set_number(driver, element, value):
    """Types a value over a number input's and leaves it (its change event), as a user would."""
    from selenium.webdriver.common.keys import Keys
    element.click()
    element.send_keys(Keys.CONTROL, "a")
    element.send_keys(str(value) + Keys.TAB)


# Pixels of the full frame on screen, looked at in the browser (it decodes PNGs much faster
# than Python does): the colours found in columns x0 .. x1 - 1, at most `limit` of them.
FRAME_COLOURS = """
const [x0, x1, limit, done] = arguments, blob = window.hsoView.lastFinal.blob;
createImageBitmap(blob, {colorSpaceConversion: 'none', premultiplyAlpha: 'none'}).then((bitmap) => {
  const c = new OffscreenCanvas(bitmap.width, bitmap.height), g = c.getContext('2d');
  g.drawImage(bitmap, 0, 0);
  const d = g.getImageData(0, 0, bitmap.width, bitmap.height).data, found = new Set();
  for (let y = 0; y < bitmap.height && found.size < limit; ++y)
    for (let x = x0; x < Math.min(x1, bitmap.width); ++x) {
      const i = 4 * (y * bitmap.width + x);
      found.add(d[i] * 65536 + d[i + 1] * 256 + d[i + 2]);
    }
  done([...found].map((v) => [v >> 16, (v >> 8) & 255, v & 255]));
});"""


def frame_colours(driver, x0=0, x1=1 << 30, limit=1 << 30):
    return {tuple(c) for c in driver.execute_async_script(FRAME_COLOURS, x0, x1, limit)}


def columns_blank(driver, x0, x1):
    return frame_colours(driver, x0, x1, 2) == {(0, 0, 0)}


def command_png(driver, hso_render, tmp):
    """The page's command for the frame on screen, run, and that frame: both PNGs."""
    command = driver.find_element("id", "command").text.strip()
    _, tf, png = last_final(driver)
    return command, png, render_with_hso_render(hso_render, command, tf, tmp)


def check_command(driver, hso_render, tmp, what, fragment):
    """The page's command says `fragment`; that command, run, writes the frame on screen."""
    command, png, reference = command_png(driver, hso_render, tmp)
    check(f"{what}: the frame equals `{command}` byte for byte", png == reference and fragment in command,
          f"{len(png)} vs {len(reference)} bytes")
    return png


def check_says(driver, what, fragment):
    """The page's command for the frame on screen says `fragment` (the tests above and
    view_features run such commands; this one is not run again)."""
    command = driver.find_element("id", "command").text
    check(f"{what}: the command says {fragment}", fragment in command, command)
    return last_final(driver)[2]


def oriented_session(driver, hso_view, hso_render, data, tmp, downloads, screenshot):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select
    nhdr = oriented_tooth(tmp, data)
    with View(hso_view, nhdr) as v:
        driver.get(v.url)
        s = wait_final(driver, 0)
        check("the page loads and shows a full frame", s["finals"] == 1 and s["error"] == "", str(s))
        check("the first frames climb the ladder: a quarter, a half, the full size", s["ladder"] == [0, 1, 2],
              str(s["ladder"]))
        print(f"     (first frame {s['first']:.0f} ms after the page began loading; not a test)")
        frame = driver.find_element("id", "frame")
        check("the frame is the chosen size", frame.size["width"] == 512 and frame.size["height"] == 512,
              str(frame.size))
        check("the orientation cube shows the patient's left from the default view", s["front"] == "L", s["front"])
        # The rest at 256x256: a quarter of the pixels to render, encode and look at.
        Select(driver.find_element("id", "size")).select_by_value("256")
        s = wait_final(driver, s["finals"])
        check("the size control sets the frame's size", frame.size["width"] == 256
              and "w=256&h=256" in last_final(driver)[0], str(frame.size))
        _, tf0, png0 = last_final(driver)

        # Presets: the tooth's own and the uint8 ones; the CT ones only when asked for.
        listed = lambda: [o.get_attribute("value") for o in Select(driver.find_element("id", "preset")).options]  # noqa: E731
        shown = listed()
        check("the presets listed suit the data", "tooth" in shown and "ramp" in shown and "ct-bone" not in shown
              and "cthead-bone" not in shown, str(shown))
        click(driver, "all-presets")
        check("'all presets' lists the rest", "ct-bone" in listed() and len(listed()) > len(shown))

        # Drag to orbit: 60 px right in steps; rungs below the full frame show on the way.
        cube0 = driver.execute_script("return document.getElementById('orientation-cube').toDataURL();")
        chain = ActionChains(driver).move_to_element(frame).click_and_hold()
        for _ in range(12):
            chain.move_by_offset(5, 0).pause(0.05)
        chain.release().perform()
        s = wait_final(driver, s["finals"])
        _, _, png1 = last_final(driver)
        check("a drag orbits the view", abs(s["view"]["az"] - (-24.0)) < 1e-9 and s["view"]["el"] == 20, str(s["view"]))
        check("coarser frames were shown while dragging", s["previews"] >= 3, str(s))
        check("the dragged view is another image", png1 != png0)
        check("the ladder after the drag ends with the full frame", s["ladder"][-1:] == [2], str(s["ladder"]))
        cube1 = driver.execute_script("return document.getElementById('orientation-cube').toDataURL();")
        check("the orientation cube turns with the camera", cube1 != cube0)

        # Shift-drag pans; the wheel zooms.
        ActionChains(driver).move_to_element(frame).key_down(Keys.SHIFT).click_and_hold() \
            .move_by_offset(0, 32).release().key_up(Keys.SHIFT).perform()
        s = wait_final(driver, s["finals"])
        check("shift-drag pans", s["view"]["panx"] == 0 and abs(s["view"]["pany"] - 32 / 256) < 1e-9, str(s["view"]))
        before = s["view"]["dist"]
        driver.execute_script("""document.getElementById('viewport').dispatchEvent(
            new WheelEvent('wheel', {deltaY: -200, bubbles: true, cancelable: true}));""")
        s = wait_final(driver, s["finals"])
        check("the wheel zooms in", s["view"]["dist"] < before, str(s["view"]))
        _, _, png2 = last_final(driver)

        # A click on an empty spot of the editor adds a point there.
        editor = driver.find_element("id", "tf-editor")
        w, h = editor.size["width"], editor.size["height"]
        ActionChains(driver).move_to_element_with_offset(editor, int(w * 0.62) - w // 2,
                                                         int(h * 0.15) - h // 2).click().perform()
        s = wait_final(driver, s["finals"])
        _, tf3, png3 = last_final(driver)
        check("a click in the editor adds a control point",
              len(tf3.strip().splitlines()) == len(tf0.strip().splitlines()) + 1, tf3)
        check("the edited function gives another image", png3 != png2)
        check_command(driver, hso_render, tmp, "the edited function", "--tf view.tf")

        # Window and level as numbers: the function's span and centre.
        window = driver.find_element("id", "window-value")
        level = driver.find_element("id", "level-value")
        span = float(window.get_attribute("value"))
        check("the window is shown as a number (the function's span)", span == 255, str(span))
        slices0 = pane_images(driver)
        set_number(driver, window, 128)
        s = wait_final(driver, s["finals"])
        _, tf4, png4 = last_final(driver)
        scalars = [float(line.split()[0]) for line in tf4.strip().splitlines()]
        centre = float(level.get_attribute("value"))
        check("a typed window narrows the function about its level",
              abs(scalars[-1] - scalars[0] - 128) < 1e-3 and abs((scalars[0] + scalars[-1]) / 2 - centre) < 1e-3,
              f"{scalars} level {centre}")
        check("the narrower window gives another image", png4 != png3)
        check("the slices show the new window", pane_images(driver) != slices0)
        set_number(driver, level, centre + 20)
        s = wait_final(driver, s["finals"])
        _, tf5, _ = last_final(driver)
        check("a typed level shifts it", abs(float(tf5.split()[0]) - (scalars[0] + 20)) < 1e-3, tf5)

        # Back to the tooth's preset, then MIP and MinIP.
        Select(driver.find_element("id", "preset")).select_by_value("tooth")
        s = wait_final(driver, s["finals"])
        _, tf_tooth, composite = last_final(driver)
        driver.find_element("css selector", "input[name=mode][value=mip]").click()
        s = wait_final(driver, s["finals"])
        _, tf_mip, mip = last_final(driver)
        check("MIP starts with an opaque grey ramp over the window",
              tf_mip == "0 0 0 0 1\n255 1 1 1 1\n", repr(tf_mip))
        check("MIP differs from composite", mip != composite)
        check_says(driver, "MIP", "--mode mip")
        driver.find_element("css selector", "input[name=mode][value=minip]").click()
        s = wait_final(driver, s["finals"])
        _, _, minip = last_final(driver)
        check("MinIP differs from MIP", minip != mip and minip != composite)
        driver.find_element("css selector", "input[name=mode][value=composite]").click()
        s = wait_final(driver, s["finals"])
        _, tf_back, _ = last_final(driver)
        check("back in composite, its function returns", tf_back == tf_tooth, tf_back)

        # The anterior button: the picture of hso-render --view anterior itself.
        click(driver, "view-anterior")
        s = wait_final(driver, s["finals"])
        _, _, anterior = last_final(driver)
        out = os.path.join(tmp, "anterior.png")
        subprocess.run([hso_render, nhdr, "--tf", "tooth", "--view", "anterior", "--size", "256x256", "-o", out, "--quiet"],
                       check=True, timeout=120, stderr=subprocess.PIPE)
        with open(out, "rb") as f:
            check("the anterior button shows `hso-render FILE --tf tooth --view anterior`", f.read() == anterior)
        check("the orientation cube faces A", s["front"] == "A", s["front"])
        click(driver, "view-superior")
        s = wait_final(driver, s["finals"])
        check("the superior button: the cube faces S", s["front"] == "S", s["front"])
        click(driver, "view-anterior")
        s = wait_final(driver, s["finals"])

        # A clip plane through the centre with normal +x (the patient's left, the image's right
        # from the front) removes the image's left half.
        click(driver, "clip-x")
        s = wait_final(driver, s["finals"])
        clipped = check_command(driver, hso_render, tmp, "a clip plane", "--clip 1 0 0")
        check("the clip plane removes the clipped half", columns_blank(driver, 0, 128)
              and not columns_blank(driver, 129, 256))
        d0 = s["planes"][0]["d"]
        driver.find_element("css selector", "input[name=drag][value=clip]").click()
        ActionChains(driver).move_to_element(frame).click_and_hold().move_by_offset(40, 0).release().perform()
        s = wait_final(driver, s["finals"])
        _, _, moved = last_final(driver)
        # (The plane runs along the view, so its far edge in the volume, blank up to about
        # column 128 + 35, is what follows the pointer's 40 pixels.)
        check("a drag moves the plane along its normal, with the pointer", s["planes"][0]["d"] < d0
              and columns_blank(driver, 0, 155) and moved != clipped, f"d {d0} -> {s['planes'][0]['d']}")
        driver.find_element("css selector", "input[name=drag][value=orbit]").click()
        set_number(driver, driver.find_element("css selector", "#clip-planes .clip-d"), d0)
        s = wait_final(driver, s["finals"])
        _, _, back = last_final(driver)
        check("a plane is set by number", s["planes"][0]["d"] == d0 and back == clipped, str(s["planes"]))
        driver.find_element("css selector", "#clip-planes li button").click()  # flip
        s = wait_final(driver, s["finals"])
        check_says(driver, "a flipped plane", f"--clip -1 0 0 {-d0:g}")
        check("flipped, it keeps the other half", columns_blank(driver, 128, 256) and not columns_blank(driver, 0, 127))
        driver.find_elements("css selector", "#clip-planes li button")[1].click()  # remove
        s = wait_final(driver, s["finals"])
        check("the plane is removed", s["planes"] == [] and "--clip" not in driver.find_element("id", "command").text)

        # The crop box: the upper half of z kept.
        set_number(driver, driver.find_element("id", "crop-z0"), 80)
        s = wait_final(driver, s["finals"])
        cropped = check_says(driver, "the crop box", "--crop 0 102 0 93 80 160")
        check("the crop box changes the picture", cropped != anterior)
        click(driver, "crop")
        s = wait_final(driver, s["finals"])
        click(driver, "shade")
        s = wait_final(driver, s["finals"])
        shaded = check_says(driver, "shading", "--shade")
        check("shading changes the picture", shaded != anterior)

        # The slice panes: axial, coronal, sagittal, with the patient's letters; a click in the
        # axial pane moves the crosshair, and the other two panes show the slices through it.
        captions = [e.text for e in driver.find_elements("css selector", "#slices figcaption")]
        check("three slice panes: axial, coronal, sagittal", [c.split()[0] for c in captions]
              == ["axial", "coronal", "sagittal"], str(captions))
        before, loads, cursor0 = pane_images(driver), s["slice_loads"], s["cursor"]
        pane = driver.find_elements("css selector", "#slices canvas")[0]
        side = pane.size["width"]
        ActionChains(driver).move_to_element_with_offset(pane, side // 4 - side // 2, side // 3 - side // 2).click().perform()
        s = wait_slices(driver, loads)
        after = pane_images(driver)
        check("a click in the axial pane moves the cursor in x and y, not z",
              s["cursor"][2] == cursor0[2] and s["cursor"][0] != cursor0[0] and s["cursor"][1] != cursor0[1],
              f"{cursor0} -> {s['cursor']}")
        check("the coronal and sagittal panes show the new slices, the axial its crosshair",
              after[1] != before[1] and after[2] != before[2] and after[0] != before[0])
        x, y, z = s["cursor"]
        shown_value = f"voxel ({x}, {y}, {z}) = {raw_voxel(data, x, y, z)}"
        end = time.monotonic() + 30
        while shown_value not in driver.find_element("id", "cursor-info").text and time.monotonic() < end:
            time.sleep(0.02)
        info = driver.find_element("id", "cursor-info").text
        check("the cursor's voxel and value are shown", shown_value in info, info)
        loads = s["slice_loads"]
        driver.execute_script("""document.querySelectorAll('#slices canvas')[0].dispatchEvent(
            new WheelEvent('wheel', {deltaY: -100, bubbles: true, cancelable: true}));""")
        s = wait_slices(driver, loads)
        check("the wheel steps the axial pane to the next slice", s["cursor"][2] == z + 1, str(s["cursor"]))

        # The screenshot: the full frame as a PNG file, and the copied command run in a shell.
        _, _, on_screen = last_final(driver)
        click(driver, "screenshot")
        wait(driver, lambda s: s["screenshots"] == 1, "no screenshot")
        path = os.path.join(downloads, "tooth.png")
        end = time.monotonic() + 30
        while not os.path.exists(path) and time.monotonic() < end:
            time.sleep(0.05)
        saved = open(path, "rb").read() if os.path.exists(path) else b""
        # The PNG signature and its IHDR's width and height (the bytes are the frame the browser showed).
        size = struct.unpack(">II", saved[16:24]) if saved[:8] == b"\x89PNG\r\n\x1a\n" and saved[12:16] == b"IHDR" else None
        check("the screenshot is the full frame as a 256x256 PNG", saved == on_screen and size == (256, 256), str(size))
        click(driver, "copy-command")
        s = wait(driver, lambda s: s["copied"], "nothing copied")
        pasted = driver.execute_async_script(
            "const done = arguments[arguments.length - 1]; navigator.clipboard.readText().then(done, (e) => done(String(e)));")
        check("the copy button puts the command on the clipboard", pasted == s["copied"], pasted[:80])
        bin_dir = os.path.join(tmp, "bin")
        os.makedirs(bin_dir, exist_ok=True)
        if not os.path.exists(os.path.join(bin_dir, "hso-render")):
            os.symlink(hso_render, os.path.join(bin_dir, "hso-render"))
        shell = os.path.join(tmp, "shell")
        os.makedirs(shell, exist_ok=True)
        subprocess.run(["bash", "-e"], input=s["copied"], text=True, cwd=shell, check=True, timeout=120,
                       env={**os.environ, "PATH": bin_dir + os.pathsep + os.environ["PATH"]},
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(shell, "view.png"), "rb") as f:
            check("the copied text, pasted into a shell, writes the frame on screen", f.read() == on_screen)
        if screenshot:
            driver.save_screenshot(screenshot)
            print(f"     screenshot: {screenshot}")


def plain_session(driver, hso_view, data):
    with View(hso_view, os.path.join(data, "tooth_103x94x161_uint8.raw.gz")) as v:
        driver.get(v.url)
        s = wait_final(driver, 0)
        labels = [driver.find_element("id", f"view-{n}").text for n in ["anterior", "left", "superior"]]
        note = driver.find_element("id", "view-note").text
        check("without a patient frame the view buttons name index axes, and say so",
              labels == ["-y", "+x", "+z"] and "no patient frame" in note, f"{labels} {note!r}")
        check("the cube is labelled with index axes", s["front"] == "+x", s["front"])
        captions = [e.text.split()[0] for e in driver.find_elements("css selector", "#slices figcaption")]
        check("the slice panes are named by their planes", captions == ["xy", "xz", "yz"], str(captions))


def label_session(driver, hso_view, hso_render, tmp):
    from selenium.webdriver.support.ui import Select
    volume, table = label_map(tmp)
    with View(hso_view, volume, "--labels", table) as v:
        driver.get(v.url)
        s = wait_final(driver, 0)
        Select(driver.find_element("id", "size")).select_by_value("256")
        s = wait_final(driver, s["finals"])
        items = [e.text for e in driver.find_elements("css selector", "#label-list li")]
        check("the labels are listed with their names", items == ["0 background (opacity 0)", "1 sphere", "2 box",
                                                                    "3 slab", "7 unused"], str(items))
        check("a label map has no transfer-function editor and no projection",
              not driver.find_element("id", "tf-fields").is_displayed()
              and not driver.find_element("css selector", "input[name=mode][value=mip]").is_enabled())
        # The xy pane through z = 16 shows the sphere (centre (14, 18)) at voxel (14, 14), away
        # from the crosshair (through the cursor, (20, 18)).
        sphere_pixel = driver.execute_script("""
            const p = window.hsoView.parts.slices, pane = p.panes[0], at = p.placement(pane);
            return [Math.floor(at.x + 14.5 * at.sx), Math.floor(at.y + 14.5 * at.sy)];""")
        check("the slice shows the sphere's colour", pane_pixel(driver, 0, *sphere_pixel)[:3] == list(LABEL_COLOURS[1]),
              str(pane_pixel(driver, 0, *sphere_pixel)))
        check("the sphere's colour is in the picture", LABEL_COLOURS[1] in frame_colours(driver))
        driver.find_element("css selector", "#label-list input[data-label='1']").click()
        s = wait_final(driver, s["finals"])
        hidden = check_command(driver, hso_render, tmp, "a hidden label", "--labels view-labels.txt")
        check("hiding the sphere removes it from the picture and the slice", LABEL_COLOURS[1] not in frame_colours(driver)
              and pane_pixel(driver, 0, *sphere_pixel)[:3] == [0, 0, 0])
        set_number(driver, driver.find_element("id", "label-opacity-value"), 0.25)
        s = wait_final(driver, s["finals"])
        faint = check_says(driver, "the label opacity", "--label-opacity 0.25")
        check("the label opacity changes the picture", faint != hidden)
        click(driver, "labels-none")
        s = wait_final(driver, s["finals"])
        check("'hide all' leaves the background alone", frame_colours(driver, limit=4) == {(0, 0, 0)})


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
    if not os.path.exists(os.path.join(data, "tooth_103x94x161_uint8.raw.gz")):
        print(f"SKIP: the tooth is missing from {data}")
        return 77

    with tempfile.TemporaryDirectory() as tmp:
        downloads = os.path.join(tmp, "downloads")
        os.makedirs(downloads)
        driver = browser(downloads)
        try:
            driver.execute_cdp_cmd("Browser.grantPermissions", {
                "permissions": ["clipboardReadWrite", "clipboardSanitizedWrite"]})
            oriented_session(driver, hso_view, hso_render, data, tmp, downloads, screenshot)
            plain_session(driver, hso_view, data)
            label_session(driver, hso_view, hso_render, tmp)
            logs = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
            check("the page logged no errors", not logs, str(logs))
        finally:
            driver.quit()

    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
