"""Sphinx configuration of the regensus documentation (``make docs``)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))  # the gallery's image scraper

os.environ.setdefault("MPLBACKEND", "Agg")

import regensus  # noqa: E402

project = "regensus"
author = "the regensus developers"
copyright = "2026, the regensus developers"
release = regensus.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "figures", "Thumbs.db", ".DS_Store", "gallery/README.rst"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

autosummary_generate = True
autosummary_ignore_module_all = False
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# the PyData theme, as NumPy, xarray and pvlib use: a wide content column for the CLI's usage
# lines, code and tables, the guide in the top bar, each page's sections on the right
html_theme = "pydata_sphinx_theme"
html_theme_options = {
    "navigation_with_keys": False,
    # the sidebar's tree of the current section only: several hundred API pages each rendering
    # the whole tree would cost a third of the build
    "collapse_navigation": True,
    "navigation_depth": 2,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_title = f"regensus {release}"
html_static_path: list = []
templates_path = ["_templates"]

sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "image_scrapers": ("_scraper",),
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
}


def _write_generated(app):
    """The CLI reference and the file formats, generated from the code that defines them."""
    from regensus.cli import build_parser
    from regensus.output.formats import FORMATS

    out = HERE / "_generated"
    out.mkdir(exist_ok=True)
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    lines = ["Command line reference", "======================", "",
             "Every subcommand's ``--help``, as ``regensus`` prints it: each option with its "
             "unit and default, and two or three examples.", ""]
    for name, sp in sub.choices.items():
        lines += [f"regensus {name}", "-" * (9 + len(name)), "", ".. code-block:: text", ""]
        lines += [f"   {line}" if line else "" for line in sp.format_help().splitlines()]
        lines.append("")
    (out / "cli.rst").write_text("\n".join(lines), encoding="utf-8")
    lines = ["Input file formats", "==================", "",
             "The files the commands read (``regensus formats NAME`` prints the same). Each "
             "example below is read back by the test suite through the command's own reader.",
             ""]
    for f in FORMATS.values():
        lines += [f.title[0].upper() + f.title[1:] + f" (``{f.name}``)",
                  "-" * (len(f.title) + len(f.name) + 7), "",
                  f"Read by: ``{f.used_by}``.", "", " ".join(f.description.split()), "",
                  ".. code-block:: " + ("toml" if f.suffix == ".toml" else "text"), ""]
        lines += [f"   {line}" if line else "" for line in f.example.strip("\n").splitlines()]
        lines.append("")
        if f.shipped:
            lines += [f"A fuller example: {f.shipped}.", ""]
    (out / "formats.rst").write_text("\n".join(lines), encoding="utf-8")


def setup(app):
    app.connect("builder-inited", _write_generated)
