"""Sphinx configuration of drakeloop's documentation site (`bash docs/build`)."""

import sys
from importlib import metadata
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "drakeloop"
author = "the drakeloop authors"
copyright = "2026, the drakeloop authors"
release = metadata.version("drakeloop")
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
    "drakeloop_reference",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "README.md", "auto_examples/*.ipynb",
                    "auto_examples/*.py", "auto_examples/*.zip", "**/*.codeobj.json"]
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3

# The API reference, generated from the docstrings at every build (reference/api/).
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "undoc-members": False,
                           "show-inheritance": False}
autodoc_typehints = "none"  # the docstrings state shapes and units
autodoc_member_order = "bysource"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_ivar = True  # a dataclass's Attributes: once, beside its fields
autodoc_inherit_docstrings = False  # gymnasium's own step() docstrings are not ours

# The gallery: every examples/*.py runs at each build; its figures are kept.
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/.*\.py$",  # run them all, not only plot_*
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "run_stale_examples": True,
    "within_subsection_order": "FileNameSortKey",
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "plot_gallery": "True",
    "min_reported_time": 0,
    "show_signature": False,
}

html_theme = "furo"
html_title = f"drakeloop {release}"
html_static_path = ["_static"]
html_css_files = ["drakeloop.css"]
nitpicky = False
suppress_warnings = ["config.cache"]  # sphinx_gallery_conf holds functions
