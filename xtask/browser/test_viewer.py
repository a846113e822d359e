"""The viewer in a real browser: the distribution's headless Chromium, driven by
Playwright's Python client (system browser, nothing downloaded), on the pages that
`cargo xtask browser` wrote (manifest in STRAGEN_BROWSER_CASES).

Checked on every page, opened from file:// with the network off: no console error, no
page error, no failed request and no request leaving the page's folder; every viewer's
canvas drawn (pixels other than the background); the tips' positions the page reports
after seek(k) equal, within 1e-9 m, Pinocchio's forward kinematics of the URDF at the
joint positions of frame k; the slider, the play button and the keys change the frame.
Figures (size, time to the first drawn frame) are written to figures.json.
"""

import json
import math
import os
import pathlib
import sys
import time

import numpy as np
import pinocchio as pin
import pytest
from playwright.sync_api import sync_playwright

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "oracles"))
from urdf_xml import mimic_map  # noqa: E402

MANIFEST = json.loads(pathlib.Path(os.environ["STRAGEN_BROWSER_CASES"]).read_text())
SHOTS = pathlib.Path(MANIFEST["screenshots"])
TIP_TOL = 1e-9
BACKGROUND = (0xFB, 0xFB, 0xF8)
ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
FIGURES = {}


@pytest.fixture(scope="module")
def browser():
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=MANIFEST["chromium"], args=ARGS)
        yield b
        b.close()
    (SHOTS / "figures.json").write_text(json.dumps(FIGURES, indent=1, sort_keys=True))


class Page:
    """A page opened from file:// with every console message, error and request kept."""

    def __init__(self, browser, path):
        self.path = pathlib.Path(path)
        self.context = browser.new_context(viewport={"width": 1200, "height": 900}, offline=True)
        self.page = self.context.new_page()
        self.errors, self.failed, self.requests = [], [], []
        self.page.on("console", lambda m: m.type in ("error", "warning") and self.errors.append(f"{m.type}: {m.text}"))
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.on("requestfailed", lambda r: self.failed.append(f"{r.url}: {r.failure}"))
        self.page.on("request", lambda r: self.requests.append(r.url))
        start = time.perf_counter()
        self.page.goto(self.path.as_uri())
        self.page.wait_for_function("window.stragenViewer && window.stragenViewer.frameCount() > 0")
        self.seconds = time.perf_counter() - start

    def viewer(self, k, expression):
        return self.page.evaluate(f"(() => {{ const v = window.stragenViewers[{k}]; return {expression}; }})()")

    def close(self):
        self.context.close()


@pytest.mark.parametrize("spec", MANIFEST["pages"], ids=lambda s: pathlib.Path(s["file"]).name)
def test_the_page_opens_clean_and_draws(browser, spec):
    page = Page(browser, spec["file"])
    try:
        assert page.page.evaluate("window.stragenViewers.length") == spec["viewers"]
        assert page.errors == [], page.errors
        assert page.failed == [], page.failed
        folder = page.path.parent.resolve()
        for url in page.requests:
            assert url.startswith("file://") or url.startswith("data:"), url
            if url.startswith("file://"):
                local = pathlib.Path(url[len("file://"):]).resolve()
                assert folder in local.parents or local == page.path.resolve(), url
        FIGURES[page.path.name] = {
            "bytes": page.path.stat().st_size,
            "seconds_to_first_frame": round(page.seconds, 3),
        }
        for k in range(spec["viewers"]):
            canvas = page.page.locator(".sv-canvas").nth(k)
            canvas.scroll_into_view_if_needed()
            shot = SHOTS / f"{page.path.stem}-viewer{k}.png"
            png = canvas.screenshot(path=str(shot))
            pixels = page.page.evaluate(
                """async (bytes) => {
                    const blob = new Blob([new Uint8Array(bytes)], {type: "image/png"});
                    const bitmap = await createImageBitmap(blob);
                    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
                    const g = c.getContext("2d");
                    g.drawImage(bitmap, 0, 0);
                    const d = g.getImageData(0, 0, bitmap.width, bitmap.height).data;
                    let other = 0;
                    for (let i = 0; i < d.length; i += 4) {
                        if (Math.abs(d[i] - %d) + Math.abs(d[i + 1] - %d) + Math.abs(d[i + 2] - %d) > 30) other++;
                    }
                    return [other, d.length / 4];
                }""" % BACKGROUND,
                list(png),
            )
            other, total = pixels
            assert other > 0.01 * total, f"viewer {k}: only {other} of {total} pixels drawn"
    finally:
        page.close()


def pinocchio_tips(urdf, joints, tips):
    """A function from the independent joints' positions to the tips' world positions."""
    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    mimics = mimic_map(urdf)
    index = {name: k for k, name in enumerate(joints)}
    frames = [model.getFrameId(t, pin.FrameType.BODY) for t in tips]
    movable = {model.names[i]: model.joints[i] for i in range(1, model.njoints)}

    def tips_at(q_independent):
        q = pin.neutral(model)
        for name, joint in movable.items():
            a, m, o = mimics[name]
            value = m * q_independent[index[a]] + o
            if joint.nq == 2:
                q[joint.idx_q], q[joint.idx_q + 1] = math.cos(value), math.sin(value)
            else:
                q[joint.idx_q] = value
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        return [np.array(data.oMf[f].translation) for f in frames]

    return tips_at


@pytest.mark.parametrize(
    "case", MANIFEST["cases"], ids=lambda c: f"{pathlib.Path(c['page']).stem}-{c['viewer']}-{c['name']}"
)
def test_tips_after_seek_match_pinocchio(browser, case):
    page = Page(browser, case["page"])
    try:
        k = case["viewer"]
        names = page.viewer(k, "v.trajectories()")
        assert case["name"] in names, names
        page.viewer(k, f"v.select({names.index(case['name'])})")
        assert page.viewer(k, "v.frameCount()") == case["frames"]
        tips = page.viewer(k, "v.tips()")
        assert tips, "the view has tips"
        fk = pinocchio_tips(case["urdf"], case["joints"], tips)
        worst = 0.0
        for check in case["checks"]:
            assert page.viewer(k, f"v.seek({check['frame']})") == check["frame"]
            expected = fk(check["q"])
            for tip, want in zip(tips, expected):
                got = np.array(page.viewer(k, f"v.linkPosition({json.dumps(tip)})"))
                err = np.abs(got - want).max()
                worst = max(worst, err)
                assert err < TIP_TOL, f"frame {check['frame']}, {tip}: {err:.3e} m from Pinocchio"
        FIGURES.setdefault("tips_vs_pinocchio_m", {})[f"{pathlib.Path(case['page']).name}:{case['name']}"] = worst
        assert page.errors == [], page.errors
    finally:
        page.close()


@pytest.mark.parametrize("spec", MANIFEST["pages"][:2], ids=lambda s: pathlib.Path(s["file"]).name)
def test_the_controls_change_the_frame(browser, spec):
    page = Page(browser, spec["file"])
    try:
        p = page.page
        assert page.viewer(0, "v.frame()") == 0
        # The slider: keys on it move it, and the frame follows.
        slider = p.locator(".sv-slider").first
        slider.focus()
        for _ in range(3):
            p.keyboard.press("ArrowRight")
        assert page.viewer(0, "v.frame()") == 3
        assert slider.input_value() == "3"
        # The play button plays, and pauses.
        p.locator(".sv-play").first.click()
        p.wait_for_function("window.stragenViewer.frame() > 3", timeout=10_000)
        assert page.viewer(0, "v.isPlaying()")
        p.locator(".sv-play").first.click()
        assert not page.viewer(0, "v.isPlaying()")
        stopped = page.viewer(0, "v.frame()")
        p.wait_for_timeout(200)
        assert page.viewer(0, "v.frame()") == stopped
        assert p.locator(".sv-frame").first.inner_text().startswith(f"frame {stopped + 1} / ")
        # Keys on the canvas: End, Home, →, space.
        p.locator(".sv-canvas").first.click()
        p.keyboard.press("End")
        assert page.viewer(0, "v.frame()") == page.viewer(0, "v.frameCount()") - 1
        p.keyboard.press("Home")
        p.keyboard.press("ArrowRight")
        assert page.viewer(0, "v.frame()") == 1
        p.keyboard.press(" ")
        assert page.viewer(0, "v.isPlaying()")
        p.keyboard.press(" ")
        assert not page.viewer(0, "v.isPlaying()")
        # Orbit by dragging redraws a different picture.
        canvas = p.locator(".sv-canvas").first
        before = canvas.screenshot()
        box = canvas.bounding_box()
        p.mouse.move(box["x"] + 300, box["y"] + 300)
        p.mouse.down()
        p.mouse.move(box["x"] + 420, box["y"] + 330, steps=5)
        p.mouse.up()
        assert canvas.screenshot() != before
        assert page.errors == [], page.errors
    finally:
        page.close()


@pytest.mark.parametrize("spec", MANIFEST["pages"], ids=lambda s: pathlib.Path(s["file"]).name)
def test_collision_geometry_and_contacts_are_drawn(browser, spec):
    """The collision-geometry box swaps the links' drawing for their collision shapes;
    a frame in contact names its pairs and is drawn (screenshots kept for the README)."""
    page = Page(browser, spec["file"])
    try:
        for k in range(spec["viewers"]):
            canvas = page.page.locator(".sv-canvas").nth(k)
            canvas.scroll_into_view_if_needed()
            # Every page written here carries its robot's collision geometry.
            assert page.viewer(k, "v.showCollision(true)"), f"viewer {k}: no collision geometry"
            page.viewer(k, "v.showCollision(false)")
            visual = page.viewer(k, "v.facesDrawn()")
            assert page.viewer(k, "v.showCollision(true)")
            collision = page.viewer(k, "v.facesDrawn()")
            assert collision > 0 and collision != visual, (visual, collision)
            frames = page.viewer(k, "v.contactFrames()")
            FIGURES.setdefault(page.path.name, {})[f"viewer{k}_frames_in_contact"] = len(frames)
            if frames:
                page.viewer(k, f"v.seek({frames[len(frames) // 2]})")
                pairs = page.viewer(k, "v.contacts()")
                assert pairs and all(len(p) == 2 for p in pairs), pairs
                label = page.page.locator(".sv-contact").nth(k).inner_text()
                assert label.startswith("contact: ") and " × ".join(pairs[0]) in label, label
                canvas.screenshot(path=str(SHOTS / f"{page.path.stem}-viewer{k}-contact.png"))
            free = next((f for f in range(page.viewer(k, "v.frameCount()")) if f not in set(frames)), None)
            if free is not None:
                page.viewer(k, f"v.seek({free})")
                assert page.viewer(k, "v.contacts()") == []
                assert page.page.locator(".sv-contact").nth(k).inner_text() == ""
        assert page.errors == [], page.errors
    finally:
        page.close()


def test_the_report_leads_with_the_result_and_frames_its_viewers(browser):
    """report.html: the paper's table beside ours on the first screen (1200 × 900), every
    plot an image that loads, each robot's viewer page in a frame that draws — and nothing
    fetched from outside the report's folder."""
    spec = MANIFEST["report"]
    path = pathlib.Path(spec["file"])
    context = browser.new_context(viewport={"width": 1200, "height": 900}, offline=True)
    page = context.new_page()
    errors, requests = [], []
    page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
    page.on("console", lambda m: m.type == "error" and errors.append(f"console: {m.text}"))
    page.on("request", lambda r: requests.append(r.url))
    try:
        page.goto(path.as_uri())
        heading = page.locator("h2").first
        assert heading.inner_text().startswith("The result"), heading.inner_text()
        table = page.locator("table").first
        box = table.bounding_box()
        assert box["y"] + box["height"] <= 900, f"the paper's table ends at {box['y'] + box['height']} px"
        assert "425 / 418" in table.inner_text()
        page.screenshot(path=str(SHOTS / "report-first-screen.png"))
        images = page.locator("img")
        assert images.count() >= 20
        for k in range(images.count()):
            image = images.nth(k)
            image.scroll_into_view_if_needed()
            page.wait_for_function("(img) => img.complete", arg=image.element_handle())
            assert image.evaluate("(img) => img.naturalWidth") > 0, image.get_attribute("src")
        frames = page.locator("iframe")
        assert [frames.nth(k).get_attribute("src") for k in range(frames.count())] == spec["frames"]
        for k in range(frames.count()):
            frames.nth(k).scroll_into_view_if_needed()
            frame = frames.nth(k).element_handle().content_frame()
            frame.wait_for_function("window.stragenViewer && window.stragenViewer.frameCount() > 0")
            assert frame.evaluate("window.stragenViewers.length") == 1
        page.screenshot(path=str(SHOTS / "report-viewer.png"))
        folder = path.parent.resolve()
        for url in requests:
            assert url.startswith("file://") or url.startswith("data:"), url
            if url.startswith("file://"):
                assert folder in pathlib.Path(url[len("file://"):]).resolve().parents, url
        FIGURES["report.html"] = {"bytes": path.stat().st_size}
        assert errors == [], errors
    finally:
        context.close()
