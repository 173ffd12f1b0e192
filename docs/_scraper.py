"""An image scraper for sphinx-gallery that finds the matplotlib ``Figure`` objects an example
made. regensus builds its figures without pyplot (the user's state stays untouched), so
sphinx-gallery's own scraper, which asks pyplot, would find none."""

from __future__ import annotations


#: the gallery's resolution: a 6.4 in figure is 830 px, the width of the theme's content column,
#: so that a legend's 7 pt text is 12-13 px on the page (at 90 dpi it was 9 px: unreadable)
GALLERY_DPI = 130


def figure_scraper(block, block_vars, gallery_conf):
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen = block_vars.setdefault("_regensus_seen", set())
    namespace = block_vars["example_globals"]
    figures = [v for v in namespace.values() if isinstance(v, Figure) and id(v) not in seen]
    paths = []
    for fig, path in zip(figures, block_vars["image_path_iterator"]):
        fig.savefig(path, dpi=GALLERY_DPI)
        seen.add(id(fig))
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


def _get_sg_image_scraper():
    """What sphinx-gallery calls for an image scraper given by module name (``"_scraper"``),
    which, unlike a function, keeps the configuration cacheable."""
    return figure_scraper
