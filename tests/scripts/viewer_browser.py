#!/usr/bin/python3
"""viewer_browser.py CHROMIUM WORK_DIR: opens the pages that viewer_browser.sh wrote in headless
Chromium (WebGL through SwiftShader) and checks what they show against the result files:

- no console error, no exception, nothing reported by the page;
- benchmark 3 at t = 0 and mid-plan: screenshots that are not blank and differ from each other;
  the cube's red where the page's camera projects the cube's pose from /trajectory (and little red
  anywhere else); each robot's colour around its base;
- benchmark 3's scenario (the start state): the cube at its start pose, the goal region's green;
- the tree overlay of a file written with --save-tree changes the picture;
- benchmark 1's page: its size, and the time from navigation until the animation plays;
- finding one's way: from the default camera world +x points right and z up on the screen (robot A
  left of robot B); the axes gizmo shows x red, y green, z blue in its corner with its letters, its
  red pointing where the camera projects +x, before and after a drag turns the camera, and "Reset
  view" brings +x back to the right; the floor grid's lines (0.1 m cells at z = 0) appear where
  the lattice projects and not between; a label with each robot's and each surface's name on
  screen at its point, drawn, not overlapping; each robot in a tint of its own, shown in its label;
  the two Pandas of a scenario in two different tints;
- goals with an orientation (an up face, a yaw range): the goal's label says them (in degrees);
  the yaw range is a wedge on the goal box's floor whose drawn vertices span the range about the
  support's normal and whose green shows inside those angles and not outside; the cube's faces
  are marked, the up face's mark on top in green at the plan's end and not at its start; a goal
  without either says "goal" and draws neither;
- a run without a plan: the panel lists the nodes of /closest (mode, time) nearest first, the cube
  drawn at the first; a click on the second entry draws the cube at its pose (red there on the
  screen); a marker at each node's cube position; the run's diagnosis shown;
- the timeline: one segment per run of a mode in /trajectory, each at least MIN_SEGMENT_PX wide,
  inside the timeline, none over another, each with a hover box giving its mode and its start and
  end times; a click on the final placement's segment shows the plan's end.

Prints the measurements; exits 1 with the reasons when a check fails."""
import json
import os
import sys
import time

import h5py
import numpy as np
import yaml
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Browser  # noqa: E402

CUBE_RED = (219, 31, 26)        # the cube's colour (view/scene.cpp), before lighting
ROBOT_COLOURS = {"A": (242, 153, 38), "B": (51, 115, 230)}
MAX_PAGE_BYTES = 5_000_000
MAX_START_MS = 2000
MIN_SEGMENT_PX = 5              # a short mode must still be this wide on the timeline
AXIS_COLOURS = {"x": (211, 47, 47), "y": (46, 125, 50), "z": (21, 101, 192)}  # the gizmo (viewer.html)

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
    url = "file://" + os.path.abspath(path)
    if browser.evaluate("location.href").split("#")[0] == url:
        browser.navigate("about:blank")  # a new fragment alone would not load the page again
    browser.navigate(url + fragment)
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
    """The picture of the 3-D scene alone: the panel under it and the axes gizmo in its corner
    have colours of their own."""
    box = browser.evaluate("(() => { const r = document.querySelector('#view canvas').getBoundingClientRect();"
                           " return [r.left, r.top, r.right, r.bottom]; })()")
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    masked = image.copy()
    masked[:y0] = masked[y1:] = 0
    masked[:, :x0] = masked[:, x1:] = 0
    g = browser.evaluate("dcgplanViewer.gizmo()")
    masked[int(g["top"]):int(g["top"] + g["height"]) + 1, int(g["left"]):int(g["left"] + g["width"]) + 1] = 0
    return masked


def rect(browser, selector_js):
    """The bounding box [left, top, right, bottom] of the element that `selector_js` evaluates to."""
    return browser.evaluate(f"(() => {{ const r = ({selector_js}).getBoundingClientRect();"
                            " return [r.left, r.top, r.right, r.bottom]; })()")


def click(browser, element_id):
    browser.evaluate(f"document.getElementById('{element_id}').click(); true")
    browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")


def mouse(browser, kind, x, y, buttons=0):
    browser.call("Input.dispatchMouseEvent", type=kind, x=float(x), y=float(y), button="left" if kind != "mouseMoved" or buttons else "none",
                 buttons=buttons, clickCount=1 if kind in ("mousePressed", "mouseReleased") else 0)


def direction(a, b):
    d = np.array([b["x"] - a["x"], b["y"] - a["y"]], float)
    return d / max(np.linalg.norm(d), 1e-9)


def angle_deg(u, v):
    return float(np.degrees(np.arccos(np.clip(np.dot(u, v), -1, 1))))


def close_to(pixels, colour, tolerance=40):
    return np.abs(pixels[..., :3].astype(int) - np.array(colour)).sum(axis=-1) < tolerance


def check_cube(image, centre, box, label, held=False):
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
    # A held cube is partly hidden by the fingers and the hand: its centre may be behind them, and
    # a tenth of its box is enough there.
    check(near or held, f"{label}: no cube red within 3 px of the cube's projected centre ({cx}, {cy})")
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


def screenshot(browser, work, name):
    path = os.path.join(work, name)
    browser.screenshot(path)
    return load(path)


def rgb_of(hex_colour):
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


def check_orientation(browser, world, label):
    """From the camera as it is: world +x to the right on the screen, z up, robot A left of B.
    Returns the screen direction of +x."""
    bases = [np.array(r["base"], float) for r in world["robots"].values()]
    c = np.mean(bases + [world["object_pose"][0][:3]], axis=0)
    o, px, pz = project(browser, c), project(browser, c + [0.3, 0, 0]), project(browser, c + [0, 0, 0.3])
    dx, dz = direction(o, px), direction(o, pz)
    print(f"{label}: on the screen +x points ({dx[0]:+.2f}, {dx[1]:+.2f}), +z ({dz[0]:+.2f}, {dz[1]:+.2f}) (y down)")
    check(dx[0] > 0.9, f"{label}: world +x does not point to the right on the screen ({dx[0]:+.2f}, {dx[1]:+.2f})")
    check(dz[1] < -0.9, f"{label}: world +z does not point up on the screen ({dz[0]:+.2f}, {dz[1]:+.2f})")
    names = list(world["robots"])
    if len(names) >= 2:
        a, b = (project(browser, world["robots"][n]["base"]) for n in names[:2])
        check(a["x"] < b["x"], f"{label}: robot {names[0]} (x = {world['robots'][names[0]]['base'][0]:.2f}) is drawn right of "
              f"robot {names[1]} (x = {world['robots'][names[1]]['base'][0]:.2f})")
    return dx


def gizmo_axes(browser, image, label):
    """The gizmo's square, and per axis the count of its colour's pixels in it and their mean
    direction from the gizmo's centre (screen, y down)."""
    g = browser.evaluate("dcgplanViewer.gizmo()")
    image = image.copy()
    for r in browser.evaluate("[...document.querySelectorAll('#gizmo-labels .axis-label')].map(e => "
                              "(b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect()))"):
        image[int(r[1]):int(np.ceil(r[3])) + 1, int(r[0]):int(np.ceil(r[2])) + 1] = 0  # the letters share the colours
    x0, y0 = int(round(g["left"])), int(round(g["top"]))
    patch = image[y0:y0 + int(g["height"]), x0:x0 + int(g["width"])]
    centre = np.array([g["centre"]["x"] - x0, g["centre"]["y"] - y0])
    axes = {}
    for axis, colour in AXIS_COLOURS.items():
        ys, xs = np.nonzero(close_to(patch, colour))
        offset = np.array([xs.mean(), ys.mean()]) - centre if len(xs) else np.zeros(2)
        axes[axis] = (len(xs), offset / max(np.linalg.norm(offset), 1e-9), float(np.linalg.norm(offset)))
    print(f"{label}: gizmo at ({x0}, {y0}) {int(g['width'])}x{int(g['height'])} px; " +
          ", ".join(f"{a} {n} px towards ({d[0]:+.2f}, {d[1]:+.2f})" for a, (n, d, _) in axes.items()))
    return g, axes


def check_gizmo(browser, work, world, label):
    """The axes gizmo in a corner: three arrows in x red, y green, z blue with their letters; its
    red arrow points where the camera projects +x, and keeps doing so when a drag turns the
    camera; "Reset view" turns +x back to the right."""
    canvas = rect(browser, "document.querySelector('#view canvas')")
    image = screenshot(browser, work, "gizmo_default.png")
    g, axes = gizmo_axes(browser, image, label + ", default camera")
    near_corner = (min(g["left"] - canvas[0], canvas[2] - g["left"] - g["width"]) < 24 and
                   min(g["top"] - canvas[1], canvas[3] - g["top"] - g["height"]) < 24)
    check(near_corner and g["width"] <= 160 and g["height"] <= 160,
          f"{label}: the gizmo is not a small square in a corner of the canvas ({g}, canvas {canvas})")
    for axis, (count, _, _) in axes.items():
        check(count >= 20, f"{label}: the gizmo shows {count} pixels of the {axis} axis's colour")
    letters = browser.evaluate("[...document.querySelectorAll('#gizmo-labels .axis-label')].map(e => "
                               "({text: e.textContent, r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect()),"
                               " colour: getComputedStyle(e).color}))")
    check(sorted(e["text"] for e in letters) == ["x", "y", "z"], f"{label}: the gizmo's letters are {letters}")
    for e in letters:
        if e["text"] not in g["tips"]:
            continue
        cx, cy = (e["r"][0] + e["r"][2]) / 2, (e["r"][1] + e["r"][3]) / 2
        tip = g["tips"][e["text"]]
        inside = g["left"] <= cx <= g["left"] + g["width"] and g["top"] <= cy <= g["top"] + g["height"]
        check(inside, f"{label}: the gizmo's letter {e['text']} at ({cx:.0f}, {cy:.0f}) is outside the gizmo")
        check(np.hypot(cx - tip["x"], cy - tip["y"]) < 15,
              f"{label}: the gizmo's letter {e['text']} at ({cx:.0f}, {cy:.0f}) is not at its axis's tip ({tip['x']:.0f}, {tip['y']:.0f})")
        want = "rgb({}, {}, {})".format(*AXIS_COLOURS[e["text"]])
        check(e["colour"] == want, f"{label}: the gizmo's letter {e['text']} is {e['colour']}, not its axis's {want}")
    x_screen = check_orientation(browser, world, label + ", default camera")
    _, red, _ = axes["x"]
    _, blue, _ = axes["z"]
    check(angle_deg(red, x_screen) < 15, f"{label}: the gizmo's x points ({red[0]:+.2f}, {red[1]:+.2f}), the camera "
          f"projects +x to ({x_screen[0]:+.2f}, {x_screen[1]:+.2f})")
    check(blue[1] < -0.9, f"{label}: the gizmo's z does not point up ({blue[0]:+.2f}, {blue[1]:+.2f})")

    # A drag to the left across the canvas turns the camera about z (the orbit controls).
    x, y = (canvas[0] + canvas[2]) / 2, (canvas[1] + canvas[3]) / 2
    mouse(browser, "mouseMoved", x, y)
    mouse(browser, "mousePressed", x, y, buttons=1)
    for step in range(1, 11):
        mouse(browser, "mouseMoved", x - 10 * step, y, buttons=1)
    mouse(browser, "mouseReleased", x - 100, y)
    browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")
    o = project(browser, np.zeros(3))
    turned = direction(o, project(browser, [0.3, 0, 0]))
    image = screenshot(browser, work, "gizmo_turned.png")
    _, axes_turned = gizmo_axes(browser, image, label + ", after a drag")
    _, red_turned, _ = axes_turned["x"]
    for axis, (count, _, _) in axes_turned.items():
        check(count >= 20, f"{label}: after the drag the gizmo shows {count} pixels of the {axis} axis's colour")
    print(f"{label}: after the drag the camera projects +x to ({turned[0]:+.2f}, {turned[1]:+.2f})")
    check(angle_deg(turned, x_screen) > 15, f"{label}: the drag did not turn the camera")
    check(angle_deg(red_turned, red) > 10, f"{label}: the gizmo did not turn with the camera")
    check(angle_deg(red_turned, turned) < 15, f"{label}: after the drag the gizmo's x points ({red_turned[0]:+.2f}, "
          f"{red_turned[1]:+.2f}), the camera projects +x to ({turned[0]:+.2f}, {turned[1]:+.2f})")
    click(browser, "reset")
    check_orientation(browser, world, label + ", after Reset view")


def check_grid(browser, work, label):
    """The floor grid: 0.1 m cells at z = 0. Turning it off changes the picture on both families of
    its lines where they project (halfway along the cells' edges) and hardly at the cells' centres."""
    grid = browser.evaluate("dcgplanViewer.grid()")
    check(abs(grid["cell"] - 0.1) < 1e-9 and abs(grid["z"]) < 0.002, f"{label}: the grid is {grid}")
    check(grid["visible"], f"{label}: the grid is not shown by default")
    on = canvas_only(browser, screenshot(browser, work, "grid_on.png"))
    click(browser, "show-grid")
    off = canvas_only(browser, screenshot(browser, work, "grid_off.png"))
    click(browser, "show-grid")
    changed = np.abs(on.astype(int) - off.astype(int)).sum(axis=-1) > 12
    h, w = changed.shape
    cell, z = 0.1, 0.0
    xs = np.arange(grid["min"][0], grid["max"][0] - cell / 2, cell)
    ys = np.arange(grid["min"][1], grid["max"][1] - cell / 2, cell)
    samples = {"x = const": [], "y = const": [], "centres": []}
    for i, gx in enumerate(xs):
        for j, gy in enumerate(ys):
            if (i + j) % 2:  # half the cells, as a checkerboard: every line is sampled
                continue
            corner = project(browser, (gx, gy, z))
            a, b = project(browser, (gx + cell, gy, z)), project(browser, (gx, gy + cell, z))
            # Only cells drawn large enough to tell their edges from their centre.
            if min(abs(a["x"] - corner["x"]) + abs(a["y"] - corner["y"]), abs(b["x"] - corner["x"]) + abs(b["y"] - corner["y"])) < 14:
                continue
            for family, point in (("x = const", (gx, gy + cell / 2, z)), ("y = const", (gx + cell / 2, gy, z)),
                                  ("centres", (gx + cell / 2, gy + cell / 2, z))):
                p = project(browser, point)
                px, py = int(round(p["x"])), int(round(p["y"]))
                if not (p["inFront"] and 2 <= px < w - 2 and 2 <= py < h - 2) or not on[py, px].any():
                    continue  # off the canvas, or under the gizmo
                if family == "centres":
                    samples[family].append(changed[py, px])
                else:
                    samples[family].append(changed[py - 1:py + 2, px - 1:px + 2].any())
    share = {family: (np.mean(v) if v else float("nan"), len(v)) for family, v in samples.items()}
    print(f"{label}: grid {grid['min']}..{grid['max']} m; {changed.sum()} pixels change without it; " +
          ", ".join(f"{100 * m:.0f}% of {n} points on {f}" if f != "centres" else f"{100 * m:.0f}% of {n} cell centres"
                    for f, (m, n) in share.items()) + " change")
    for family in ("x = const", "y = const"):
        m, n = share[family]
        check(n >= 20 and m >= 0.7, f"{label}: the grid's lines {family} are not where they project ({100 * m:.0f}% of {n} points)")
    m, n = share["centres"]
    check(n >= 20 and m <= 0.15, f"{label}: the grid changes the picture at its cells' centres ({100 * m:.0f}% of {n})")


def check_labels(browser, work, robots, surfaces, label):
    """A label with each robot's name at its base and each surface's name at its top face's centre:
    on the canvas, drawn (hiding the labels changes those pixels), not over one another; a robot's
    label shows its tint. `robots` and `surfaces`: {name: point}."""
    check(browser.evaluate("document.getElementById('show-labels').checked"), f"{label}: the labels are off by default")
    canvas = rect(browser, "document.querySelector('#view canvas')")
    shown = browser.evaluate("[...document.querySelectorAll('#labels .label')].map(e => ({text: e.textContent.trim(), "
                             "robot: e.dataset.robot || null, surface: e.dataset.surface || null, "
                             "visible: getComputedStyle(e).display !== 'none' && getComputedStyle(document.getElementById('labels')).display !== 'none', "
                             "r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect()), "
                             "swatch: (s => s ? (b => [b.left, b.top, b.right, b.bottom])(s.getBoundingClientRect()) : null)(e.querySelector('.swatch'))}))")
    image_on = screenshot(browser, work, "labels_on.png")
    click(browser, "show-labels")
    image_off = screenshot(browser, work, "labels_off.png")
    click(browser, "show-labels")
    tints = {r["name"]: r["tint"] for r in browser.evaluate("dcgplanViewer.robots()")}
    found = []
    for kind, named in (("robot", robots), ("surface", surfaces)):
        for name, point in named.items():
            matches = [e for e in shown if e["text"] == name and e[kind] == name]
            if not check(len(matches) == 1, f"{label}: {len(matches)} labels for {kind} {name}"):
                continue
            e = matches[0]
            found.append(e)
            x0, y0, x1, y1 = e["r"]
            anchor = project(browser, point)
            on_canvas = e["visible"] and x0 >= canvas[0] and y0 >= canvas[1] and x1 <= canvas[2] and y1 <= canvas[3]
            check(on_canvas, f"{label}: the label of {kind} {name} is not shown on the canvas ({e['r']})")
            if kind == "robot":  # under its base, centred
                at_point = abs((x0 + x1) / 2 - anchor["x"]) < 3 and 0 <= y0 - anchor["y"] <= 20
            else:
                at_point = x0 - 2 <= anchor["x"] <= x1 + 2 and y0 - 2 <= anchor["y"] <= y1 + 2
            check(at_point, f"{label}: the label of {kind} {name} at {[round(v) for v in e['r']]} is not at its point "
                  f"({anchor['x']:.0f}, {anchor['y']:.0f})")
            box = (slice(int(y0) + 1, int(y1) - 1), slice(int(x0) + 1, int(x1) - 1))
            drawn = (np.abs(image_on[box].astype(int) - image_off[box].astype(int)).sum(axis=-1) > 30).mean()
            check(drawn > 0.3, f"{label}: the label of {kind} {name} is not drawn ({100 * drawn:.0f}% of its box changes)")
            print(f"{label}: label '{name}' at ({(x0 + x1) / 2:.0f}, {y0:.0f}), its point at ({anchor['x']:.0f}, "
                  f"{anchor['y']:.0f}), {100 * drawn:.0f}% of its box drawn")
            if kind == "robot":
                if not check(e["swatch"] is not None, f"{label}: robot {name}'s label shows no colour"):
                    continue
                sx, sy = int((e["swatch"][0] + e["swatch"][2]) / 2), int((e["swatch"][1] + e["swatch"][3]) / 2)
                want = rgb_of(tints.get(name, "#000000"))
                check(close_to(image_on[sy:sy + 1, sx:sx + 1], want, 12).all(),
                      f"{label}: robot {name}'s label shows {tuple(image_on[sy, sx])}, its tint is {want}")
    for i, a in enumerate(found):
        for b in found[i + 1:]:
            overlap = max(0, min(a["r"][2], b["r"][2]) - max(a["r"][0], b["r"][0])) * \
                max(0, min(a["r"][3], b["r"][3]) - max(a["r"][1], b["r"][1]))
            check(overlap == 0, f"{label}: the labels '{a['text']}' and '{b['text']}' overlap")


def check_tints(browser, image, robots, label, expected=None):
    """Each robot in a tint of its own (the page's palette by robot index), seen around its base;
    `robots`: {name: base}; `expected`: {name: rgb} the tints must be."""
    listed = {r["name"]: r for r in browser.evaluate("dcgplanViewer.robots()")}
    check(sorted(listed) == sorted(robots), f"{label}: the page's robots are {sorted(listed)}")
    tints = {name: rgb_of(r["tint"]) for name, r in listed.items()}
    check(len(set(tints.values())) == len(tints), f"{label}: robots share a tint: {tints}")
    for name, base in robots.items():
        if name not in tints:
            continue
        if expected:
            check(np.abs(np.subtract(tints[name], expected[name])).max() <= 2,
                  f"{label}: robot {name}'s tint is {tints[name]}, not {expected[name]}")
        centre = project(browser, np.array(base, float) + [0, 0, 0.15])
        cx, cy = int(round(centre["x"])), int(round(centre["y"]))
        patch = image[max(cy - 12, 0):cy + 13, max(cx - 12, 0):cx + 13]
        own = hue_like(patch, tints[name]).mean()
        others = max([hue_like(patch, t).mean() for n, t in tints.items() if n != name] or [0])
        print(f"{label}: robot {name}, tint {listed[name]['tint']} on {listed[name]['tintedVertices']} vertices: "
              f"{100 * own:.0f}% of the pixels at its base in it, {100 * others:.0f}% in another's")
        check(own > 0.2 and others < 0.05, f"{label}: robot {name} is not drawn in its own tint at its base "
              f"({100 * own:.0f}% own, {100 * others:.0f}% another's)")


def mode_runs(h5_path):
    """(mode name, start time, end time) of each run of one mode in /trajectory, each until the next starts."""
    with h5py.File(h5_path, "r") as f:
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["modes/name"][()]]
        t, mode = f["trajectory/t"][()], f["trajectory/mode"][()]
    runs, start = [], 0
    for k in range(1, len(t) + 1):
        if k < len(t) and mode[k] == mode[start]:
            continue
        runs.append((names[mode[start]], float(t[start]), float(t[min(k, len(t) - 1)])))
        start = k
    return runs


def check_timeline(browser, runs, label):
    """One segment per run of a mode, each at least MIN_SEGMENT_PX wide, in the timeline, none over
    another, each with a hover box naming its mode with its start and end times; a click on the
    last segment shows the plan's end."""
    browser.evaluate("dcgplanViewer.setPlaying(false); true")
    timeline = rect(browser, "document.getElementById('timeline')")
    segments = browser.evaluate("[...document.querySelectorAll('#timeline .segment')].map(e => "
                                "(b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect()))")
    check(len(segments) == len(runs), f"{label}: {len(segments)} segments on the timeline for {len(runs)} runs of a mode")
    viewport = browser.evaluate("[window.innerWidth, window.innerHeight]")
    narrowest = min((r[2] - r[0] for r in segments), default=0)
    for i, (r, (name, t0, t1)) in enumerate(zip(segments, runs)):
        width = r[2] - r[0]
        check(width >= MIN_SEGMENT_PX, f"{label}: segment {i} ({name}, {t0:.2f}–{t1:.2f} s) is {width:.1f} px wide")
        check(r[0] >= timeline[0] - 0.5 and r[2] <= timeline[2] + 0.5, f"{label}: segment {i} sticks out of the timeline")
        if i > 0:
            check(r[0] >= segments[i - 1][2] - 0.5, f"{label}: segment {i} lies over segment {i - 1}")
        x, y = (r[0] + r[2]) / 2, (r[1] + r[3]) / 2
        mouse(browser, "mouseMoved", x, y)
        hit = browser.evaluate(f"(e => e && e.classList.contains('segment') ? Number(e.dataset.index) : null)"
                               f"(document.elementFromPoint({x}, {y}))")
        check(hit == i, f"{label}: pointing at segment {i}'s middle finds {hit}")
        tip = browser.evaluate("(e => ({shown: getComputedStyle(e).display !== 'none', text: e.textContent, "
                               "r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect())}))"
                               "(document.getElementById('segment-tip'))")
        times = f"{t0:.2f}–{t1:.2f} s"
        check(tip["shown"] and name in tip["text"] and times in tip["text"],
              f"{label}: hovering segment {i} shows {tip['text']!r} (shown: {tip['shown']}), not {name} and {times}")
        x0, y0, x1, y1 = tip["r"]
        check(x0 >= 0 and y0 >= 0 and x1 <= viewport[0] and y1 <= viewport[1], f"{label}: segment {i}'s hover box is off the page ({tip['r']})")
    mouse(browser, "mouseMoved", 5, 5)
    check(not browser.evaluate("getComputedStyle(document.getElementById('segment-tip')).display !== 'none'"),
          f"{label}: the hover box stays when the pointer leaves the timeline")
    if segments:
        r = segments[-1]
        x, y = (r[0] + r[2]) / 2, (r[1] + r[3]) / 2
        mouse(browser, "mousePressed", x, y, buttons=1)
        mouse(browser, "mouseReleased", x, y)
        now, mode = browser.evaluate("[dcgplanViewer.time(), dcgplanViewer.currentModeName()]")
        check(abs(now - runs[-1][2]) < 1e-3 and mode == runs[-1][0], f"{label}: a click on the last segment shows t = {now:.3f} s "
              f"in {mode}, not the end {runs[-1][2]:.3f} s in {runs[-1][0]}")
    print(f"{label}: {len(segments)} segments, the narrowest {narrowest:.1f} px; runs: " +
          ", ".join(f"{n} {a:.2f}–{b:.2f}" for n, a, b in runs))


def text_of(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def rotation_of(q):
    """The rotation matrix of a quaternion w x y z."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def goal_of(h5_path):
    """/world/goal's box and orientation, its support's frame, and the cube's pose at the start and the end."""
    with h5py.File(h5_path, "r") as f:
        g = f["world/goal"].attrs
        support = text_of(g.get("support", ""))
        frame = np.eye(3)
        if support:
            frame = rotation_of(f["world/surfaces"][support].attrs["pose"][3:7])
        poses = f["trajectory/object_pose"][()]
        return {"min": g["position_min"][()], "max": g["position_max"][()], "support": support, "frame": frame,
                "up_face": text_of(g.get("up_face", "")),
                "yaw_range": g["yaw_range"][()] if "yaw_range" in g else None,
                "size": f["world/object"].attrs["size"][()], "start": poses[0], "end": poses[-1]}


def degrees_text(radians):
    text = f"{np.degrees(radians):.1f}"
    text = text[:-2] if text.endswith(".0") else text
    return ("0" if text == "-0" else text) + "°"


def greenness(pixels):
    """How much greener than red and blue a patch is, on average (0–255)."""
    p = pixels[..., :3].astype(float)
    return float((p[..., 1] - np.maximum(p[..., 0], p[..., 2])).mean())


def patch_at(image, point, half=3):
    x, y = int(round(point["x"])), int(round(point["y"]))
    return image[max(y - half, 0):y + half + 1, max(x - half, 0):x + half + 1]


def check_goal(browser, work, h5_path, label):
    """The goal's label says its up face and its yaw range in degrees, over the goal box; the yaw
    range is a wedge on the goal box's floor from lo to hi about the support's normal (its drawn
    vertices, and its green on the screen inside those angles and not outside); with an up face,
    each face of the cube is marked and the up face's mark is on top at the plan's end, in green,
    and not at the start."""
    goal = goal_of(h5_path)
    parts = []
    if goal["up_face"]:
        parts.append(f"{goal['up_face']} up")
    if goal["yaw_range"] is not None:
        lo, hi = goal["yaw_range"]
        parts.append(f"yaw {degrees_text(lo)}–{degrees_text(hi)}")
    want = "goal: " + ", ".join(parts) if parts else "goal"
    open_page(browser, h5_path.replace(".h5", ".html"), "#t=0")
    shown = browser.evaluate("[...document.querySelectorAll('#labels .label.goal')].map(e => ({text: e.textContent.trim(), "
                             "visible: getComputedStyle(e).display !== 'none', "
                             "r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect())}))")
    if check(len(shown) == 1, f"{label}: {len(shown)} goal labels"):
        e = shown[0]
        print(f"{label}: goal label {e['text']!r}")
        check(e["text"] == want, f"{label}: the goal's label says {e['text']!r}, not {want!r}")
        if goal["yaw_range"] is not None:
            for end in goal["yaw_range"]:
                check(f"{round(float(np.degrees(end)))}°" in e["text"], f"{label}: the goal's label lacks {np.degrees(end):.0f}°")
        canvas = rect(browser, "document.querySelector('#view canvas')")
        x0, y0, x1, y1 = e["r"]
        top = (goal["min"] + goal["max"]) / 2
        top[2] = goal["max"][2]
        anchor = project(browser, top)
        check(e["visible"] and x0 >= canvas[0] and y0 >= canvas[1] and x1 <= canvas[2] and y1 <= canvas[3],
              f"{label}: the goal's label is not on the canvas ({e['r']})")
        check(abs((x0 + x1) / 2 - anchor["x"]) < 3 and 0 <= anchor["y"] - y1 <= 12,
              f"{label}: the goal's label at {[round(v) for v in e['r']]} is not over the goal box's top ({anchor['x']:.0f}, {anchor['y']:.0f})")
        image_on = screenshot(browser, work, "goal_label_on.png")
        click(browser, "show-labels")
        image_off = screenshot(browser, work, "goal_label_off.png")
        click(browser, "show-labels")
        box = (slice(int(y0) + 1, int(y1) - 1), slice(int(x0) + 1, int(x1) - 1))
        drawn = (np.abs(image_on[box].astype(int) - image_off[box].astype(int)).sum(axis=-1) > 30).mean()
        check(drawn > 0.3, f"{label}: the goal's label is not drawn ({100 * drawn:.0f}% of its box changes)")
    state = browser.evaluate("dcgplanViewer.goal()")
    centre = (goal["min"] + goal["max"]) / 2
    normal = goal["frame"][:, 2]
    if goal["yaw_range"] is None:
        check(state["wedge"] is None, f"{label}: a yaw wedge is drawn for a goal without a yaw range")
    elif check(state["wedge"] is not None and len(state["wedge"]) >= 4, f"{label}: no yaw wedge drawn"):
        lo, hi = goal["yaw_range"]
        mid = (lo + hi) / 2
        points = np.array(state["wedge"], float)
        apex, arc = points[0], points[1:]
        check(np.linalg.norm((apex - centre)[:2]) < 1e-4 and abs((apex - goal["min"]) @ normal) < 3e-3,
              f"{label}: the wedge's apex {apex} is not at the goal box's centre {centre} on its floor")
        local = (arc - apex) @ goal["frame"]  # in the support's frame
        angles = mid + np.angle(np.exp(1j * (np.arctan2(local[:, 1], local[:, 0]) - mid)))
        radii = np.hypot(local[:, 0], local[:, 1])
        print(f"{label}: wedge {np.degrees(angles.min()):.2f}°–{np.degrees(angles.max()):.2f}° (yaw_range "
              f"{np.degrees(lo):.2f}°–{np.degrees(hi):.2f}°), radius {radii.mean():.3f} m, {len(arc)} arc points")
        check(np.abs(local[:, 2]).max() < 1e-5, f"{label}: the wedge is not flat on the support's plane")
        check(abs(angles.min() - lo) < 1e-3 and abs(angles.max() - hi) < 1e-3,
              f"{label}: the wedge spans {np.degrees(angles.min()):.2f}°–{np.degrees(angles.max()):.2f}°, "
              f"not {np.degrees(lo):.2f}°–{np.degrees(hi):.2f}°")
        radius = float(radii.mean())
        check(radius >= 0.5 * min(goal["max"][:2] - goal["min"][:2]) - 1e-4, f"{label}: the wedge is {radius:.3f} m wide only")
        # On the screen, close up and with the cube away (t = 0): green inside the angles, not outside.
        browser.evaluate(f"dcgplanViewer.focus({apex[0]}, {apex[1]}, {apex[2]}, {2.5 * radius}); true")
        show_at(browser, 0)
        image = canvas_only(browser, screenshot(browser, work, f"{label.replace(' ', '_')}_wedge.png"))

        def at(angle, fraction=0.6):
            d = goal["frame"] @ np.array([np.cos(angle), np.sin(angle), 0.0])
            return project(browser, apex + fraction * radius * d)
        span = hi - lo
        inside = [patch_at(image, at(a), 1) for a in (lo + 0.25 * span, mid, hi - 0.25 * span)]
        outside = [patch_at(image, at(a), 1) for a in (lo - 0.6, hi + 0.6, mid + np.pi, mid + np.pi / 2)]
        dark = lambda patch: float(patch[..., :3].astype(float).mean())
        print(f"{label}: inside the wedge brightness {[round(dark(p)) for p in inside]}, greenness "
              f"{[round(greenness(p)) for p in inside]}; outside brightness {[round(dark(p)) for p in outside]}")
        # A dark green sector in the light green of the goal box.
        check(all(greenness(p) > 20 for p in inside) and max(dark(p) for p in inside) < min(dark(p) for p in outside) - 30,
              f"{label}: the wedge's dark green is not seen inside its angles and only there")
        click(browser, "reset")
    faces = {f["face"]: f for f in state["faces"]}
    if not goal["up_face"] and goal["yaw_range"] is None:
        check(not faces, f"{label}: the cube's faces are marked for a goal without an orientation")
        return
    check(sorted(faces) == sorted(["+x", "-x", "+y", "-y", "+z", "-z"]), f"{label}: the cube's faces marked are {sorted(faces)}")
    check([f["face"] for f in state["faces"] if f["up"]] == ([goal["up_face"]] if goal["up_face"] else []),
          f"{label}: the faces marked as the goal's are {[f['face'] for f in state['faces'] if f['up']]}")
    if not goal["up_face"]:
        return
    # The face that points up at the end of the plan, from the file: the named one.
    axes = {"+x": (0, 1), "-x": (0, -1), "+y": (1, 1), "-y": (1, -1), "+z": (2, 1), "-z": (2, -1)}
    end_rotation = rotation_of(goal["end"][3:7])
    up_in_file = max(axes, key=lambda k: axes[k][1] * end_rotation[:, axes[k][0]] @ normal)
    check(up_in_file == goal["up_face"], f"{label}: the plan ends with {up_in_file} up, not {goal['up_face']}")
    # The marks move with the cube: the up face's mark on top of it at the end (where the gripper
    # that put it down still covers it from the camera), not at the start. On the screen at the
    # start, close up: the top face shows its own mark's white letters, not the up face's tile.
    t_end = browser.evaluate("dcgplanViewer.tEnd")
    for moment, t, pose in (("end", t_end, goal["end"]), ("start", 0, goal["start"])):
        show_at(browser, t)
        marks = {f["face"]: f for f in browser.evaluate("dcgplanViewer.goal()")["faces"]}
        mark = marks[goal["up_face"]]
        facing = float(np.array(mark["normal"]) @ normal)
        top_centre = pose[:3] + goal["size"][2] / 2 * normal
        print(f"{label}: at the {moment} (t = {t:.2f} s) the {goal['up_face']} mark faces {np.round(mark['normal'], 3)} "
              f"at {np.round(mark['centre'], 4)}")
        if moment == "end":
            check(facing > 0.99 and np.linalg.norm(np.array(mark["centre"]) - top_centre) < 2e-3,
                  f"{label}: at the end the {goal['up_face']} mark faces {mark['normal']} at {mark['centre']}, not up at {top_centre}")
            continue
        check(facing < 0.5, f"{label}: at the start the {goal['up_face']} mark already faces up")
        browser.evaluate(f"dcgplanViewer.focus({pose[0]}, {pose[1]}, {pose[2]}, {2.0 * max(goal['size'])}); true")
        show_at(browser, t)
        image = canvas_only(browser, screenshot(browser, work, f"{label.replace(' ', '_')}_faces_{moment}.png"))
        _, box = cube_box(browser, pose, goal["size"])
        patch = patch_at(image, project(browser, top_centre), 8).astype(int)
        tile = ((patch[..., 1] > 1.4 * patch[..., 0]) & (patch[..., 1] > 1.3 * patch[..., 2]) & (patch[..., 1] > 90)).mean()
        white = (patch.min(axis=-1) > 200).mean()
        print(f"{label}: at the start, close up ({box[2] - box[0]:.0f} px wide), the cube's top is {100 * white:.0f}% "
              f"white letters, {100 * tile:.0f}% the up face's green")
        check(white > 0.03 and tile < 0.05, f"{label}: at the start the cube's top does not show its own mark "
              f"({100 * white:.0f}% white, {100 * tile:.0f}% green)")
        click(browser, "reset")
    check(not page_errors(browser), f"{label}: errors on the page: {page_errors(browser)}")


def check_closest(browser, work, h5_path, label):
    """A run without a plan: the panel lists /closest's nodes (mode, time) nearest first, the
    robots and the cube at the first; a click on the second shows the cube at its pose (drawn there,
    red on the screen); a marker at each node's cube position; the run's diagnosis in the panel."""
    with h5py.File(h5_path, "r") as f:
        names = [text_of(n) for n in f["modes/name"][()]]
        c = f["closest"]
        nodes = {"mode": [names[m] for m in c["mode"][()]], "t": c["t"][()], "pose": c["object_pose"][()],
                 "cost": c["cost_to_go"][()]}
        diagnosis = text_of(f["result"].attrs.get("diagnosis", ""))
        status = text_of(f["result"].attrs["status"])
        size = f["world/object"].attrs["size"][()]
        robots = set(f["world/robots"].keys())
    k = len(nodes["t"])
    print(f"{label}: status {status}, {k} nodes nearest the goal: " +
          ", ".join(f"{m} t={t:.2f} cost {c:.3f}" for m, t, c in zip(nodes["mode"], nodes["t"], nodes["cost"])))
    check(2 <= k <= 10, f"{label}: /closest holds {k} nodes")
    open_page(browser, h5_path.replace(".h5", ".html"), "#labels=0")
    show_at(browser, 0)
    rows = browser.evaluate("[...document.querySelectorAll('#closest-list button.node')].map(e => ({"
                            "mode: e.querySelector('.mode').textContent, t: e.querySelector('.t').textContent, "
                            "current: e.classList.contains('current'), "
                            "r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect())}))")
    viewport = browser.evaluate("[window.innerWidth, window.innerHeight]")
    check(len(rows) == k, f"{label}: the panel lists {len(rows)} nodes, /closest holds {k}")
    for i, (row, mode, t) in enumerate(zip(rows, nodes["mode"], nodes["t"])):
        check(row["mode"].endswith(f"({mode})") and row["t"] == f"t = {t:.2f} s",
              f"{label}: entry {i + 1} says {row['mode']!r} {row['t']!r}, /closest has {mode} at t = {t:.2f} s")
        x0, y0, x1, y1 = row["r"]
        check(x1 > x0 and y1 > y0 and x0 >= 0 and y0 >= 0 and x1 <= viewport[0] and y1 <= viewport[1],
              f"{label}: entry {i + 1} is not on the page ({row['r']})")
    check([r["current"] for r in rows][:1] == [True] and sum(r["current"] for r in rows) == 1,
          f"{label}: the first entry is not the one shown")
    pose = browser.evaluate("dcgplanViewer.cubePose()")
    check(np.abs(np.array(pose[:3]) - nodes["pose"][0][:3]).max() < 1e-4, f"{label}: the cube is drawn at {pose[:3]}, "
          f"not at the first node's {nodes['pose'][0][:3]}")
    state = browser.evaluate("dcgplanViewer.closest()")
    markers = np.array([n["marker"] for n in state["nodes"]], float)
    check(markers.shape == (k, 3) and np.abs(markers - nodes["pose"][:, :3]).max() < 1e-4,
          f"{label}: the markers are not at the nodes' cube positions")
    first = canvas_only(browser, screenshot(browser, work, "closest_first.png"))
    if len(rows) >= 2:
        x0, y0, x1, y1 = rows[1]["r"]
        mouse(browser, "mouseMoved", (x0 + x1) / 2, (y0 + y1) / 2)
        mouse(browser, "mousePressed", (x0 + x1) / 2, (y0 + y1) / 2, buttons=1)
        mouse(browser, "mouseReleased", (x0 + x1) / 2, (y0 + y1) / 2)
        browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")
        state = browser.evaluate("dcgplanViewer.closest()")
        check(state["selected"] == 1, f"{label}: a click on the second entry shows node {state['selected']}")
        current = browser.evaluate("[...document.querySelectorAll('#closest-list button.node')].map(e => e.classList.contains('current'))")
        check(current[:2] == [False, True], f"{label}: after the click the highlighted entries are {current}")
        pose = np.array(browser.evaluate("dcgplanViewer.cubePose()"), float)
        want = nodes["pose"][1]
        check(np.abs(pose[:3] - want[:3]).max() < 1e-4 and abs(abs(pose[3:] @ want[3:]) - 1) < 1e-4,
              f"{label}: after the click the cube is drawn at {pose}, not at the second node's {want}")
        mode_now = browser.evaluate("document.getElementById('mode-now').textContent")
        check(f"node 2 of {k}" in mode_now and nodes["mode"][1] in mode_now, f"{label}: under the timeline: {mode_now!r}")
        image = canvas_only(browser, screenshot(browser, work, "closest_second.png"))
        centre, box = cube_box(browser, want, size)
        check_cube(image, centre, box, f"{label}, second node", held=nodes["mode"][1].split(":")[0] in robots)
        moved = np.linalg.norm(nodes["pose"][1][:3] - nodes["pose"][0][:3])
        changed = (np.abs(first.astype(int) - image.astype(int)).sum(axis=-1) > 30).sum()
        print(f"{label}: the second node's cube is {100 * moved:.1f} cm from the first's; {changed} pixels change")
        check(changed > 30, f"{label}: showing the second node changes nothing on the screen")
    shown = browser.evaluate("(e => e ? {text: e.textContent, visible: e.offsetHeight > 0 && getComputedStyle(e).display !== 'none', "
                             "r: (b => [b.left, b.top, b.right, b.bottom])(e.getBoundingClientRect())} : null)"
                             "(document.getElementById('diagnosis'))")
    print(f"{label}: diagnosis {diagnosis!r}")
    check(bool(diagnosis), f"{label}: the file has no diagnosis to show")
    if check(shown is not None, f"{label}: the panel has no diagnosis"):
        x0, y0, x1, y1 = shown["r"]
        check(shown["text"] == diagnosis and shown["visible"] and y0 >= 0 and y1 <= viewport[1] and x1 <= viewport[0],
              f"{label}: the panel shows the diagnosis {shown['text']!r} (visible: {shown['visible']}, at {shown['r']}), "
              f"the file says {diagnosis!r}")
    check(not page_errors(browser), f"{label}: errors on the page: {page_errors(browser)}")


def world_of(h5_path):
    with h5py.File(h5_path, "r") as f:
        robots = {}
        for name in (n.decode() if isinstance(n, bytes) else n for n in f["world/robots"].attrs["names"]):
            robots[name] = {"base": f["world/robots"][name].attrs["base_pose"][:3]}
        surfaces = {}
        for name in (n.decode() if isinstance(n, bytes) else n for n in f["world/surfaces"].attrs["names"]):
            surfaces[name] = f["world/surfaces"][name].attrs["pose"][:3]
        tr = f["trajectory"]
        return {"robots": robots, "surfaces": surfaces, "t": tr["t"][()], "object_pose": tr["object_pose"][()],
                "size": f["world/object"].attrs["size"][()], "goal_min": f["world/goal"].attrs["position_min"][()],
                "goal_max": f["world/goal"].attrs["position_max"][()]}


def main():
    chromium, work = sys.argv[1], sys.argv[2]
    browser = Browser(chromium)
    measurements = {}
    try:
        # --- benchmark 3: two times of the plan
        world = world_of(os.path.join(work, "benchmark3.h5"))
        # The pictures of the scene without the labels over it (they come in the robots' colours).
        open_page(browser, os.path.join(work, "benchmark3.html"), "#t=0&labels=0")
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
            mid_t = t
            label = f"benchmark 3 {label} (t={t:.2f} s, mode {browser.evaluate('dcgplanViewer.currentModeName()')})"
            check_not_blank(image, label)
            centre, box = cube_box(browser, world["object_pose"][k], world["size"])
            check_cube(image, centre, box, label)
            check_robots(browser, image, world, label)
        changed = (np.abs(shots[0].astype(int) - shots[1].astype(int)).sum(axis=-1) > 30).mean()
        print(f"benchmark 3: {100 * changed:.1f}% of the pixels differ between t=0 and mid-plan")
        check(changed > 0.005, "benchmark 3: the screenshots at t=0 and mid-plan do not differ")
        check_tints(browser, shots[1], {n: r["base"] for n, r in world["robots"].items()}, "benchmark 3 mid-plan",
                    expected=ROBOT_COLOURS)
        check(not page_errors(browser), f"benchmark 3: errors on the page: {page_errors(browser)}")

        # --- benchmark 3 as it opens: orientation, gizmo, grid, labels, timeline
        open_page(browser, os.path.join(work, "benchmark3.html"), "#t=0")
        check_labels(browser, work, {n: r["base"] for n, r in world["robots"].items()}, world["surfaces"], "benchmark 3")
        check_grid(browser, work, "benchmark 3")
        check_gizmo(browser, work, world, "benchmark 3")
        check_timeline(browser, mode_runs(os.path.join(work, "benchmark3.h5")), "benchmark 3")
        mouse(browser, "mouseMoved", 5, 5)
        show_at(browser, mid_t)  # the picture for the docs: mid-plan, as the page opens
        browser.screenshot(os.path.join(work, "benchmark3_view.png"))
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
        check_timeline(browser, mode_runs(os.path.join(work, "benchmark1.h5")), "benchmark 1")
        check(not page_errors(browser), f"benchmark 1: errors: {page_errors(browser)}")

        # --- goals with an orientation: the label, the yaw wedge, the cube's faces
        check_goal(browser, work, os.path.join(work, "goal_yaw_range.h5"), "goal yaw range")
        check_goal(browser, work, os.path.join(work, "goal_up_face.h5"), "goal up face")
        check_goal(browser, work, os.path.join(work, "benchmark1.h5"), "benchmark 1 goal")

        # --- a run without a plan: the nodes nearest the goal
        check_closest(browser, work, os.path.join(work, "failed.h5"), "no plan")

        # --- two Pandas of one URDF (white meshes): two tints, two labels
        pandas = os.path.join(work, "two_pandas.html")
        if os.path.exists(pandas):
            with open(os.path.join(work, "two_pandas.yaml")) as f:
                scenario = yaml.safe_load(f)
            robots = {r["name"]: r["base_pose"]["position"] for r in scenario["robots"]}
            surfaces = {s["name"]: s["pose"]["position"] for s in scenario["surfaces"]}
            open_page(browser, pandas, "#labels=0")
            show_at(browser, 0)
            image = canvas_only(browser, screenshot(browser, work, "two_pandas.png"))
            check_not_blank(image, "two Pandas")
            check_tints(browser, image, robots, "two Pandas")
            for r in browser.evaluate("dcgplanViewer.robots()"):
                check(r["tintedVertices"] > 1000, f"two Pandas: only {r['tintedVertices']} of robot {r['name']}'s vertices tinted")
            click(browser, "show-labels")
            check_labels(browser, work, robots, surfaces, "two Pandas")
            check_orientation(browser, {"robots": {n: {"base": b} for n, b in robots.items()},
                                        "object_pose": [scenario["object"]["start_pose"]["position"]]}, "two Pandas")
            check(not page_errors(browser), f"two Pandas: errors: {page_errors(browser)}")
        else:
            print("two Pandas: not checked (no Panda description to write the page)")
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
