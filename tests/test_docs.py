"""The documentation: every code block in the README and the site runs and prints
what the page shows; the site builds with warnings as errors and its gallery
executed, its generated reference names everything the code has, and its index and
a gallery page open in Chromium with their figures."""

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from chromium import LoadedImages, Screenshot

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(p for p in DOCS.rglob("*.md") if not {
    "_build", "auto_examples"} & set(p.relative_to(DOCS).parts) and p.name != "README.md")]
FENCE = re.compile(r"^(?P<indent> *)```(?P<language>[\w-]*)\n(?P<body>.*?)^(?P=indent)```$",
                   re.M | re.S)
SHELLS = ("bash", "sh", "shell")
LONG = "# long:"  # a shell block's first line that says it is not run here, and how long
_RAN = {}  # block → its output: a command two pages show (the README's) runs once


def Blocks(page: Path) -> list[dict]:
    """The page's fenced blocks in order: language, body (dedented), and the
    plain or text block that follows one directly (what the page says it prints)."""
    text = page.read_text()
    blocks = []
    for match in FENCE.finditer(text):
        indent = len(match["indent"])
        body = "\n".join(line[indent:] for line in match["body"].splitlines())
        blocks.append(dict(language=match["language"], body=body, start=match.start(),
                           end=match.end(), line=text[:match.start()].count("\n") + 1))
    for block, following in zip(blocks, blocks[1:]):
        between = text[block["end"]:following["start"]]
        if following["language"] in ("", "text") and not between.strip():
            block["shown"] = following["body"]
    return blocks


def _Marked(page: Path, block: dict) -> bool:
    """The README's marked example: tests/test_readme_example.py runs it and
    checks what it finds."""
    return page.name == "README.md" and page.read_text()[:block["start"]].rstrip() \
        .endswith("<!-- example -->")


def Runnable(page: Path) -> list[dict]:
    return [b for b in Blocks(page) if (b["language"] == "python" and not _Marked(page, b))
            or (b["language"] in SHELLS and not b["body"].startswith(LONG))]


def test_every_shell_block_is_run_or_says_how_long_it_takes():
    for page in PAGES:
        for block in Blocks(page):
            if block["language"] in SHELLS and block["body"].startswith(LONG):
                wall = block["body"].splitlines()[0][len(LONG):]
                assert re.search(r"\d+(\.\d+)?\s*(s|min|h)\b|a minute|minutes", wall), (
                    f"{page}:{block['line']}: '{LONG}' gives no wall time")
            assert block["language"] in ("python", "text", "yaml", "", *SHELLS), (
                f"{page}:{block['line']}: a block in {block['language']!r}")


@pytest.mark.parametrize("page", [p for p in PAGES if Runnable(p)],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_the_page_s_code_runs_and_prints_what_it_shows(page):
    """Each block in order, in the repository's root (a page's blocks may use what
    the one before wrote under out/); Python in a fresh interpreter, shell with
    bash -e. A block followed by a plain block must print that block's first
    line."""
    for block in Runnable(page):
        where = f"{page.relative_to(ROOT)}:{block['line']}"
        if block["body"] not in _RAN:
            command = ([sys.executable, "-c", block["body"]] if block["language"] == "python"
                       else ["bash", "-euo", "pipefail", "-c", block["body"]])
            done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True,
                                  timeout=600)
            assert done.returncode == 0, (
                f"{where}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
            _RAN[block["body"]] = done.stdout
        if "shown" in block:
            first = block["shown"].strip().splitlines()[0]
            printed = _RAN[block["body"]]
            assert first in printed, f"{where} prints\n{printed}\nnot\n{first}"


# ---------------------------------------------------------------- the built site


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site built as `bash docs/build` builds it (fresh, -W, the gallery run),
    into a folder of the test's."""
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-E", "-W", "--keep-going", "-b", "html",
         "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
        cwd=ROOT, capture_output=True, text=True, timeout=1200,
        env={**os.environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-6000:]
    return out / "html"


def test_the_site_builds_with_every_gallery_script_run_and_its_figures(site):
    examples = sorted(p.stem for p in (ROOT / "examples").glob("*.py"))
    assert len(examples) >= 7
    for name in examples:
        page = (site / "auto_examples" / f"{name}.html").read_text()
        assert "sphx-glr-single-img" in page or "sphx-glr-multi-img" in page, (
            f"{name}: no figure on its page")
        assert "Out:" in page or "sphx-glr-script-out" in page, f"{name}: no output"
    figures = list((site / "_images").glob("sphx_glr_*.png"))
    assert len(figures) >= len(examples)


def test_the_reference_names_every_verb_option_kind_field_and_effect(site):
    from drakeloop.cli import Parser
    from drakeloop.diagrams.scenario import KINDS
    from drakeloop.effects import EFFECTS

    cli = (site / "reference" / "cli.html").read_text()

    def Walk(parser, prefix):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, child in action.choices.items():
                    yield from Walk(child, f"{prefix} {name}")
            if not isinstance(action, argparse._HelpAction):
                for option in action.option_strings:
                    yield prefix, option
    pairs = list(Walk(Parser(), "drakeloop"))
    assert len(pairs) > 100
    for verb, option in pairs:
        assert verb in cli and option in cli, (verb, option)
    scenario = (site / "reference" / "scenario.html").read_text()
    for kind in KINDS:
        assert f"!{kind.__name__}" in scenario
        for field in kind.__dataclass_fields__:
            assert f">{field}<" in scenario, (kind.__name__, field)
    effects = (site / "reference" / "effects.html").read_text()
    for name, cls in EFFECTS.items():
        assert f'id="effect-{name.replace("_", "-")}"' in effects, name
        for parameter in getattr(cls, "parameters", ()):
            assert f">{parameter.name}<" in effects, (name, parameter.name)
    api = (site / "reference" / "api" / "drakeloop.optimisation.gap.workflow.html")
    assert "RunGap" in api.read_text()


def test_the_index_and_a_gallery_page_open_in_chromium_with_their_images(site, browser):
    index = site / "index.html"
    images, broken = LoadedImages(browser, index, site / "probed_index.html")
    assert images >= 1 and broken == 0
    gallery = site / "auto_examples" / "plot_find_hidden_friction.html"
    images, broken = LoadedImages(browser, gallery, site / "auto_examples" / "probed.html")
    assert images >= 1 and broken == 0
    pixels = Screenshot(browser, gallery, site / "gallery.png", wait_ms=2000,
                        size=(1100, 1600))
    assert (pixels.min(axis=2) < 0.9).mean() > 0.05  # text and a figure, not blank
