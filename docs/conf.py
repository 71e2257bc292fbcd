"""Sphinx configuration of the frontview documentation (``make docs``: warnings are errors)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))
sys.path.insert(0, str(HERE / "_ext"))

import frontview  # noqa: E402

project = "frontview"
author = "frontview developers"
copyright = "2026, frontview developers"
release = version = frontview.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax from the package, not a CDN: the site works offline
    "sphinx.ext.intersphinx",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "frontview_docs",  # _ext/: the scenario, schema and CLI references from the code
]

# numpydoc: the docstrings' own sections, no autosummary tables of every member
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
autodoc_typehints = "none"
autodoc_default_options = {"members": True, "undoc-members": False}
autodoc_member_order = "bysource"

intersphinx_mapping: dict[str, tuple[str, str | None]] = {}  # offline builds

sphinx_gallery_conf = {
    "examples_dirs": ["gallery"],
    "gallery_dirs": ["auto_gallery"],
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "plot_gallery": os.environ.get("FRONTVIEW_DOCS_GALLERY", "True"),
    # no sg_execution_times page: it loads its table scripts from a CDN (the site is offline)
    "write_computation_times": False,
}

exclude_patterns = ["_build", "gallery", "_generated", "auto_gallery/*.ipynb",
                    "auto_gallery/*.py.md5"]
html_theme = "alabaster"
# wider than alabaster's 940 px: the reference tables and usage lines need the room
html_theme_options = {"page_width": "1160px", "sidebar_width": "230px"}
html_title = f"frontview {release}"
html_static_path = ["_static"]  # custom.css: alabaster loads it by that name
