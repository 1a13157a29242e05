#!/usr/bin/python3
"""viewer_browser.py CHROMIUM WORK_DIR: opens the pages that viewer_browser.sh wrote in headless
Chromium (WebGL through SwiftShader) and checks what they show against the result files:

- no console error, no exception, nothing reported by the page;
- benchmark 3 at t = 0 and mid-plan: screenshots that are not blank and differ from each other;
  the cube's red where the page's camera projects the cube's pose from /trajectory (and little red
  anywhere else); each robot's colour around its base;
- benchmark 3's scenario (the start state): the cube at its start pose, the goal region's green;
- the tree overlay of a file written with --save-tree changes the picture;
- benchmark 1's page: its size, and the time from navigation until the animation plays.

Prints the measurements; exits 1 with the reasons when a check fails."""
import json
import os
import sys
import time

import h5py
import numpy as np
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Browser  # noqa: E402

CUBE_RED = (219, 31, 26)        # the cube's colour (view/scene.cpp), before lighting
ROBOT_COLOURS = {"A": (242, 153, 38), "B": (51, 115, 230)}
MAX_PAGE_BYTES = 5_000_000
MAX_START_MS = 2000

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)
    return condition


def is_red(pixels):
    """Pixels lit from any side but of the cube's hue: red dominant."""
    r, g, b = pixels[..., 0].astype(int), pixels[..., 1].astype(int), pixels[..., 2].astype(int)
    return (r > 90) & (r > 2 * g) & (r > 2 * b)


def hue_like(pixels, colour):
    """Pixels whose chromaticity is close to `colour`'s (lighting scales brightness)."""
    p = pixels[..., :3].astype(float)
    c = np.array(colour, float)
    pn = p / np.maximum(p.sum(axis=-1, keepdims=True), 1)
    cn = c / c.sum()
    return (np.abs(pn - cn).sum(axis=-1) < 0.12) & (p.sum(axis=-1) > 120)


def load(path):
    return np.asarray(Image.open(path).convert("RGB"))


def page_errors(browser):
    reported = browser.evaluate("window.dcgplanViewer ? window.dcgplanViewer.errors : ['no viewer object']")
    title = browser.evaluate("document.title")
    errors = list(browser.errors) + list(reported or [])
    if title.startswith("error"):
        errors.append("title: " + title)
    return errors


def open_page(browser, path, fragment=""):
    browser.errors.clear()
    browser.navigate("file://" + os.path.abspath(path) + fragment)
    browser.wait_for("window.dcgplanViewer && window.dcgplanViewer.ready === true")


def show_at(browser, t):
    browser.evaluate(f"dcgplanViewer.setPlaying(false); dcgplanViewer.setTime({t}); true")
    # Two animation frames: the canvas has been composited when the screenshot is taken.
    browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")


def project(browser, point):
    x, y, z = (float(v) for v in point)
    return browser.evaluate(f"dcgplanViewer.project({x}, {y}, {z})")


def cube_box(browser, pose, size):
    """The cube's projected corners: centre pixel and bounding box on the screen."""
    w, x, y, z = pose[3:7]
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    corners = [pose[:3] + rotation @ (np.array([sx, sy, sz]) * size / 2)
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    points = [project(browser, c) for c in corners]
    centre = project(browser, pose[:3])
    xs, ys = [p["x"] for p in points], [p["y"] for p in points]
    return centre, (min(xs), min(ys), max(xs), max(ys))


def canvas_only(browser, image):
    """The picture of the 3-D view alone (the panel under it has colours of its own)."""
    box = browser.evaluate("(() => { const r = document.querySelector('#view canvas').getBoundingClientRect();"
                           " return [r.left, r.top, r.right, r.bottom]; })()")
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    masked = image.copy()
    masked[:y0] = masked[y1:] = 0
    masked[:, :x0] = masked[:, x1:] = 0
    return masked


def check_cube(image, centre, box, label):
    h, w, _ = image.shape
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w - 1), min(y1, h - 1)
    if not check(x1 > x0 and y1 > y0, f"{label}: the cube projects outside the picture ({box})"):
        return
    inside = is_red(image[y0:y1 + 1, x0:x1 + 1]).mean()
    red = is_red(image)
    red_total = red.sum()
    red_inside = red[y0:y1 + 1, x0:x1 + 1].sum()
    cx, cy = int(round(centre["x"])), int(round(centre["y"]))
    near = is_red(image[max(cy - 3, 0):cy + 4, max(cx - 3, 0):cx + 4]).any()
    print(f"{label}: cube at pixel ({cx}, {cy}), box {x1 - x0}x{y1 - y0} px, {100 * inside:.0f}% of it red, "
          f"{red_inside}/{red_total} red pixels inside it, colour at the centre {tuple(image[cy, cx])}")
    check(near, f"{label}: no cube red within 3 px of the cube's projected centre ({cx}, {cy})")
    # A held cube is partly hidden by the fingers and the hand: a tenth of its box is enough there.
    check(inside > 0.1, f"{label}: only {100 * inside:.0f}% of the cube's projected box is cube red")
    check(red_total > 0 and red_inside / red_total > 0.8, f"{label}: cube red elsewhere than at the cube's pose "
          f"({red_inside} of {red_total} red pixels inside its box)")


def check_robots(browser, image, world, label):
    for name, colour in ROBOT_COLOURS.items():
        base = np.array(world["robots"][name]["base"])
        centre = project(browser, base + [0, 0, 0.15])  # the first links above the base
        cx, cy = int(round(centre["x"])), int(round(centre["y"]))
        patch = image[max(cy - 12, 0):cy + 13, max(cx - 12, 0):cx + 13]
        share = hue_like(patch, colour).mean()
        print(f"{label}: robot {name} near pixel ({cx}, {cy}): {100 * share:.0f}% of its colour")
        check(share > 0.2, f"{label}: robot {name}'s colour not at its base (pixel {cx}, {cy})")


def check_not_blank(image, label):
    colours = len(np.unique(image.reshape(-1, 3)[::7], axis=0))
    background = (np.abs(image.astype(int) - image[5, 5].astype(int)).sum(axis=-1) < 8).mean()
    print(f"{label}: {colours} colours, {100 * background:.0f}% background")
    check(colours > 50 and background < 0.95, f"{label}: the picture is blank ({colours} colours)")


def world_of(h5_path):
    with h5py.File(h5_path, "r") as f:
        robots = {}
        for name in (n.decode() if isinstance(n, bytes) else n for n in f["world/robots"].attrs["names"]):
            robots[name] = {"base": f["world/robots"][name].attrs["base_pose"][:3]}
        tr = f["trajectory"]
        return {"robots": robots, "t": tr["t"][()], "object_pose": tr["object_pose"][()],
                "size": f["world/object"].attrs["size"][()], "goal_min": f["world/goal"].attrs["position_min"][()],
                "goal_max": f["world/goal"].attrs["position_max"][()]}


def main():
    chromium, work = sys.argv[1], sys.argv[2]
    browser = Browser(chromium)
    measurements = {}
    try:
        # --- benchmark 3: two times of the plan
        world = world_of(os.path.join(work, "benchmark3.h5"))
        open_page(browser, os.path.join(work, "benchmark3.html"), "#t=0")
        check(browser.evaluate("document.getElementById('verdict').textContent") == "verify: OK: no violations",
              "benchmark 3: the page does not show verify's verdict")
        segments = browser.evaluate("document.querySelectorAll('#timeline .segment').length")
        check(segments >= 3, f"benchmark 3: {segments} mode segments on the timeline")
        n = len(world["t"])
        shots = []
        for label, k in (("t=0", 0), ("mid-plan", n // 2)):
            # Mid-plan, the hand can hide the held cube from the camera: the first of a few times
            # in the middle of the plan at which some cube red lies at its projected centre.
            for k in ([k] if k == 0 else [n // 2, n // 3, 2 * n // 3, n // 4, 3 * n // 4]):
                t = float(world["t"][k])
                show_at(browser, t)
                path = os.path.join(work, f"benchmark3_{'start' if k == 0 else 'mid'}.png")
                browser.screenshot(path)
                image = canvas_only(browser, load(path))
                centre, _ = cube_box(browser, world["object_pose"][k], world["size"])
                cx, cy = int(round(centre["x"])), int(round(centre["y"]))
                if is_red(image[max(cy - 3, 0):cy + 4, max(cx - 3, 0):cx + 4]).any():
                    break
                print(f"benchmark 3 {label}: at t={t:.2f} s the cube is hidden at its projected centre; another time")
            shots.append(image)
            label = f"benchmark 3 {label} (t={t:.2f} s, mode {browser.evaluate('dcgplanViewer.currentModeName()')})"
            check_not_blank(image, label)
            centre, box = cube_box(browser, world["object_pose"][k], world["size"])
            check_cube(image, centre, box, label)
            check_robots(browser, image, world, label)
        changed = (np.abs(shots[0].astype(int) - shots[1].astype(int)).sum(axis=-1) > 30).mean()
        print(f"benchmark 3: {100 * changed:.1f}% of the pixels differ between t=0 and mid-plan")
        check(changed > 0.005, "benchmark 3: the screenshots at t=0 and mid-plan do not differ")
        check(not page_errors(browser), f"benchmark 3: errors on the page: {page_errors(browser)}")

        # --- the scenario's start state
        open_page(browser, os.path.join(work, "benchmark3_start.html"))
        check(browser.evaluate("dcgplanViewer.frameCount") == 1, "scenario page: not a single frame")
        show_at(browser, 0)
        path = os.path.join(work, "benchmark3_scenario.png")
        browser.screenshot(path)
        image = canvas_only(browser, load(path))
        check_not_blank(image, "scenario benchmark 3")
        start_pose = world["object_pose"][0]
        centre, box = cube_box(browser, start_pose, world["size"])
        check_cube(image, centre, box, "scenario benchmark 3")
        goal = project(browser, (world["goal_min"] + world["goal_max"]) / 2)
        gx, gy = int(round(goal["x"])), int(round(goal["y"]))
        patch = image[gy - 3:gy + 4, gx - 3:gx + 4].astype(int)
        greenish = ((patch[..., 1] > patch[..., 0] + 10) & (patch[..., 1] > patch[..., 2] + 10)).mean()
        print(f"scenario benchmark 3: goal at pixel ({gx}, {gy}), colour {tuple(image[gy, gx])}")
        check(greenish > 0.5, f"scenario benchmark 3: the goal region's green is not at the goal ({gx}, {gy})")
        check(not page_errors(browser), f"scenario page: errors: {page_errors(browser)}")

        # --- the tree overlay (benchmark 1 written with --save-tree)
        open_page(browser, os.path.join(work, "benchmark1_tree.html"), "#t=0")
        check(browser.evaluate("!document.getElementById('show-tree').disabled"), "tree page: the tree option is disabled")
        browser.screenshot(os.path.join(work, "tree_off.png"))
        browser.evaluate("document.getElementById('show-tree').click(); document.getElementById('show-path').click(); true")
        show_at(browser, 0)
        browser.screenshot(os.path.join(work, "tree_on.png"))
        off, on = load(os.path.join(work, "tree_off.png")), load(os.path.join(work, "tree_on.png"))
        changed = (np.abs(off.astype(int) - on.astype(int)).sum(axis=-1) > 30).sum()
        print(f"tree overlay: {changed} pixels change when the tree nodes and the cube path are shown")
        check(changed > 50, "tree page: showing the tree nodes and the path changes nothing")
        check(not page_errors(browser), f"tree page: errors: {page_errors(browser)}")

        # --- benchmark 1: page size and time until it plays
        page = os.path.join(work, "benchmark1.html")
        size = os.path.getsize(page)
        measurements["benchmark1_page_bytes"] = size
        check(size < MAX_PAGE_BYTES, f"benchmark 1: the page has {size} bytes (limit {MAX_PAGE_BYTES})")
        wall = time.time()
        open_page(browser, page)
        started = browser.wait_for("dcgplanViewer.firstPlayingFrameMs", timeout=20)
        measurements["benchmark1_first_playing_frame_ms"] = round(started, 1)
        measurements["benchmark1_open_wall_s"] = round(time.time() - wall, 2)
        check(browser.evaluate("dcgplanViewer.playing()"), "benchmark 1: the page does not play")
        check(started < MAX_START_MS, f"benchmark 1: the animation plays {started:.0f} ms after navigation (limit {MAX_START_MS})")
        t0 = browser.evaluate("dcgplanViewer.time()")
        time.sleep(0.5)
        t1 = browser.evaluate("dcgplanViewer.time()")
        check(t1 > t0, f"benchmark 1: time does not advance while playing ({t0} -> {t1})")
        check(not page_errors(browser), f"benchmark 1: errors: {page_errors(browser)}")
    finally:
        browser.close()
    print("measurements:", json.dumps(measurements))
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("all viewer checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
