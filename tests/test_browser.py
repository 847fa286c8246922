"""The pages a user opens, opened in a real browser (headless Chromium, the Debian
package that .ci/venv installs): the contact experiment's Meshcat recording shows
the arm and the block it presses, framed; every image of a gap report loads. The
screenshots are kept in each test's folder. Each check is first shown to fail on
a page that should fail it."""

import re

import numpy as np
import yaml
from chromium import LoadedImages, Screenshot

from drakeloop.cli import main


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
