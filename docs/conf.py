"""Sphinx configuration of pneuseat's documentation site (built by ``python docs/build.py``).

The user guide pages are the Markdown files of docs/ (read by myst-parser, so that they stay readable on their own
and on GitHub); the API reference is generated from the docstrings of ``pneuseat.__all__`` (autosummary, numpydoc);
the gallery runs every script of examples/ (sphinx-gallery). Every warning is an error in the build
(``sphinx-build -W``): a broken link, a public name without a docstring (numpydoc's GL08) or a failing example stops
it.
"""

import os
import sys
from pathlib import Path

import pneuseat

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "pneuseat"
author = "pneuseat developers"
copyright = "pneuseat developers"
release = pneuseat.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "pneuseat_constants",  # docs/_ext: the registries' tables of the API reference
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_generated/**"]  # _generated: the files pages include, not pages
templates_path = ["_templates"]
nitpicky = False

# --- Markdown (myst-parser): the pages link to `page.md#section`, GitHub's anchors of the headings up to level 4
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath", "colon_fence"]

# --- API reference: one page per public name (docs/api.rst), numpydoc renders the docstrings
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # the signatures carry them; the docstrings name the units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False  # the class template lists the members itself (docs/_templates/autosummary)
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# A public name or a public method without a docstring is an error: GL08 ("The object does not have a docstring")
# for every object autodoc documents, which is every name of pneuseat.__all__ and the public methods of its classes.
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {
    r"\.__\w+__$",  # dunder methods: the class docstring covers them
}

# --- Gallery: every script of examples/, run with its figures captured (not written to the working directory);
# `python docs/build.py --no-gallery` sets PNEUSEAT_DOCS_PLOT_GALLERY=0: the pages without running the scripts
_plot_gallery = os.environ.get("PNEUSEAT_DOCS_PLOT_GALLERY", "1") != "0"
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py$",  # run them all, not only plot_*.py
    "ignore_pattern": r"__init__\.py$",
    "plot_gallery": _plot_gallery,
    "abort_on_example_error": False,  # report every failing example, then fail the build
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "show_signature": False,
    "write_computation_times": True,
    "min_reported_time": 0,
}

# --- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"pneuseat {release}"
html_static_path: list[str] = []
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
}
html_show_sourcelink = False
