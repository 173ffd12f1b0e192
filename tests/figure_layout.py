"""Layout checks of a matplotlib figure, as a reader of a paper sees it: texts that overlap
(titles, axis labels, annotations, legends and the tick labels drawn), a legend over the data
(more than 2 % of a line's points under it), and axes with nothing drawn in them. Each text's
box is its ``get_window_extent`` after the figure's own layout, at the resolution it is saved
at; boxes that share more than 2 x 2 pixels overlap."""


def _boxes(fig, renderer):
    out = []
    def add(kind, artist, owner):
        if artist is None or not artist.get_visible():
            return
        text = getattr(artist, "get_text", lambda: "x")()
        if not str(text).strip():
            return
        bb = artist.get_window_extent(renderer)
        if bb.width > 0 and bb.height > 0:
            out.append((kind, str(text)[:30], owner, bb))
    if fig._suptitle is not None:
        add("suptitle", fig._suptitle, None)
    for ax in fig.axes:
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        for t in (ax.title, ax._left_title, ax._right_title):
            add("title", t, ax)
        add("xlabel", ax.xaxis.label, ax)
        add("ylabel", ax.yaxis.label, ax)
        for t in ax.texts:
            add("text", t, ax)
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            out.append(("legend", "legend", ax, leg.get_window_extent(renderer)))
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            lo, hi = min(lo, hi), max(lo, hi)
            for tick in axis.get_major_ticks():  # only the ticks drawn: inside the view
                if lo - 1e-9 * abs(hi - lo) <= tick.get_loc() <= hi + 1e-9 * abs(hi - lo):
                    add("tick", tick.label1, ax)
    return out


def problems(fig, dpi=110):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.get_layout_engine() is None:
        fig.set_layout_engine("tight")
    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    r = canvas.get_renderer()
    found = []
    boxes = _boxes(fig, r)
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i], boxes[j]
            if a[0] == "tick" and b[0] == "tick":
                continue
            if "legend" in (a[0], b[0]) and "tick" in (a[0], b[0]):
                continue
            if a[3].overlaps(b[3]):
                wide = min(a[3].x1, b[3].x1) - max(a[3].x0, b[3].x0)
                high = min(a[3].y1, b[3].y1) - max(a[3].y0, b[3].y0)
                if wide * high > 4.0:  # more than 2x2 pixels
                    found.append(f"overlap: {a[0]} {a[1]!r} and {b[0]} {b[1]!r}")
    for ax in fig.axes:
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        has = ax.lines or ax.collections or ax.images or ax.patches or ax.containers
        if not has:
            found.append(f"empty axes {ax.get_title()!r}")
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            bb = leg.get_window_extent(r)
            for line in ax.lines:
                xy = line.get_xydata()
                if xy.size == 0:
                    continue
                pts = ax.transData.transform(xy)
                inside = ((pts[:, 0] > bb.x0) & (pts[:, 0] < bb.x1) & (pts[:, 1] > bb.y0)
                          & (pts[:, 1] < bb.y1))
                if inside.sum() > max(2, 0.02 * len(pts)):
                    found.append(f"legend over data in {ax.get_title()!r}: {line.get_label()!r}"
                                 f" ({inside.sum()} of {len(pts)} points)")
                    break
    return found
