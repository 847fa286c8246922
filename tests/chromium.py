"""Headless Chromium for the browser tests (the Debian package that .ci/venv
installs; conftest's `browser` fixture finds it): screenshots, and a page's images
counted after its load event."""

import re
import subprocess

from matplotlib.image import imread

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
SCENE_WAIT_MS = 12_000  # swiftshader renders WebGL on the CPU: a recording loads in ~6 s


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
