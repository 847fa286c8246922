"""The pages a user opens, opened in a real browser (headless Chromium, the Debian
package that .ci/venv installs): the contact experiment's Meshcat recording shows
the arm and the block it presses, framed; every image of a gap report loads. The
screenshots are kept in each test's folder. Each check is first shown to fail on
a page that should fail it."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
import yaml
from matplotlib.image import imread

from drakeloop.cli import main

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
SCENE_WAIT_MS = 12_000  # swiftshader renders WebGL on the CPU: a recording loads in ~6 s


@pytest.fixture(scope="module")
def browser():
    found = next((path for path in map(shutil.which, BROWSERS) if path), None)
    if found is None:
        message = "no Chromium: apt-get install chromium (.ci/venv does)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return found


def _Chromium(browser, tmp_path, *arguments) -> str:
    """Runs headless Chromium with its own profile (two may run at once)."""
    result = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
         "--enable-unsafe-swiftshader", f"--user-data-dir={tmp_path / 'profile'}",
         *arguments], capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def Screenshot(browser, page, png, *, wait_ms=SCENE_WAIT_MS, size=(1100, 800)):
    _Chromium(browser, png.parent, f"--window-size={size[0]},{size[1]}",
              f"--timeout={wait_ms}", f"--screenshot={png}", page.as_uri())
    return imread(png)[..., :3]


def ColouredShare(pixels) -> float:
    """The share of the image's central half (by width and height) that is
    coloured (max − min channel > 0.25): Meshcat's background, floor and grid
    are grey; the arm's blue and the block's wood are not."""
    h, w, _ = pixels.shape
    centre = pixels[h // 4:3 * h // 4, w // 4:3 * w // 4]
    return float((centre.max(axis=2) - centre.min(axis=2) > 0.25).mean())


def test_the_contact_recording_shows_the_arm_and_the_block_framed(browser, tmp_path):
    from pydrake.geometry import Meshcat, MeshcatParams
    empty = tmp_path / "empty.html"  # the check fails on Meshcat with nothing in it
    empty.write_text(Meshcat(MeshcatParams(host="localhost")).StaticHtml())
    assert ColouredShare(Screenshot(browser, empty, tmp_path / "empty.png")) < 0.005

    out = tmp_path / "contact"
    assert main(["experiment", "contact-1d", "--duration", "1", "--out", str(out)]) == 0
    pixels = Screenshot(browser, out / "recording.html", tmp_path / "recording.png")
    # Framed: under Meshcat's default camera the arm and the block colour 0.7 % of
    # the centre (measured), the empty scene's axes 0.15 %; framed on them, 10 %.
    assert ColouredShare(pixels) > 0.03
    blue = pixels[..., 2] - pixels[..., 0] > 0.25  # the arm's links
    wood = pixels[..., 0] - pixels[..., 2] > 0.25  # the block it presses
    assert blue.mean() > 0.003 and wood.mean() > 0.003


PROBE = """<script>window.addEventListener("load", () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).length;
  document.body.setAttribute("data-images", images.length + " " + broken);
});</script>"""


def LoadedImages(browser, page, copy) -> tuple[int, int]:
    """(images, broken images) of `page` after its load event: a copy of it with
    a probe script, opened in Chromium (the page itself is not written)."""
    html = page.read_text()
    end = html.lower().rindex("</body>")
    copy.write_text(html[:end] + PROBE + html[end:])
    dom = _Chromium(browser, copy.parent, "--dump-dom", copy.as_uri())
    images, broken = re.search(r'data-images="(\d+) (\d+)"', dom).groups()
    return int(images), int(broken)


def test_every_image_of_a_gap_report_loads(browser, tmp_path):
    hidden = tmp_path / "hidden.yaml"
    hidden.write_text(yaml.safe_dump(dict(effects=[dict(
        name="effort_offset", target="stand_joint", parameters=dict(offset=0.6))])))
    assert main(["simulate", "test_stand", "--effects", str(hidden),
                 "--out", str(tmp_path / "true")]) == 0
    gap = tmp_path / "gap"
    assert main(["gap", "--scenario", "test_stand", "--log",
                 str(tmp_path / "true" / "log.parquet"),
                 "--effects", "effort_offset,coulomb_friction", "--out", str(gap)]) == 0
    report = gap / "report.html"
    before = report.read_bytes()
    images, broken = LoadedImages(browser, report, tmp_path / "probed.html")
    assert images >= 3 and broken == 0
    assert report.read_bytes() == before

    spoilt = tmp_path / "spoilt.html"  # the probe finds an image that does not load
    spoilt.write_text(re.sub(r'(src="data:image/png;base64,)[^"]{40}', r"\1AAAA",
                             before.decode(), count=1))
    assert LoadedImages(browser, spoilt, tmp_path / "probed_spoilt.html") == (
        images, 1)

    pixels = Screenshot(browser, report, tmp_path / "report.png", wait_ms=2000,
                        size=(1100, 1600))
    assert (pixels.min(axis=2) < 0.9).mean() > 0.05  # text and plots, not a blank page
    assert np.isfinite(pixels).all()
