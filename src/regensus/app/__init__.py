"""The design explorer in the browser (Panel): a live model view, and a view of each
exploration store.

``explorer(...)`` returns the app as a Panel object (for a notebook, or ``.servable()``);
``serve(...)`` runs it on a local server, the way ``regensus app`` does.
"""

from __future__ import annotations

__all__ = ["explorer", "serve", "url", "free_port"]


def explorer(stores=(), *, model="quarter", road_class: str = "C", speed: float = 20.0):
    """The app: a tab for each exploration store, then the live model view (each tab built
    when first opened).

    Parameters
    ----------
    stores : sequence of path-like
        Exploration stores made by :func:`regensus.explore` (Zarr folders).
    model : VehicleModel, str or Params
        The live view's first model.
    road_class : str
        ISO 8608 class of the live view's random road.
    speed : float
        The live view's speed [m/s].

    Returns
    -------
    panel.Tabs
    """
    import panel as pn

    from ..io.errors import RegensusInputError
    from .live import LiveModel
    from .store import StoreView, check_store

    pn.extension(notifications=False)

    def lazy(make):  # a tab is built, and drawn in the browser, once opened
        def build():
            try:
                return make()
            except RegensusInputError as exc:
                return pn.pane.Alert(str(exc), alert_type="danger")
            except Exception as exc:  # a bug of ours: one line in the page, the server goes on
                return pn.pane.Alert(f"unexpected error ({type(exc).__name__}): {exc}",
                                     alert_type="danger")
        return pn.param.ParamFunction(build, lazy=True)

    tabs = [(check_store(s).name,
             lazy(lambda s=s: StoreView(s, road_class=road_class, speed=speed).panel))
            for s in stores]
    tabs.append(("live model", lazy(lambda: LiveModel(model, road_class, speed).panel)))
    return pn.Tabs(*tabs, dynamic=True)


def serve(stores=(), *, port: int = 5006, address: str = "127.0.0.1", show: bool = False,
          threaded: bool = False, model="quarter"):
    """Serve the app on ``address:port`` (each browser session gets its own app).

    Parameters
    ----------
    stores : sequence of path-like
    port : int
        0 picks a free port (:func:`free_port`).
    address : str
        The address to listen on (127.0.0.1: this machine only).
    show : bool
        Open a browser.
    threaded : bool
        Run the server in a thread and return it (``.stop()`` ends it).
    model : VehicleModel, str or Params

    Returns
    -------
    The server (a ``StoppableThread`` when ``threaded``).
    """
    import panel as pn

    from .store import load_store

    stores = [check_store_loaded(s, load_store) for s in stores]  # read before it listens
    port = port or free_port(address)

    def app():
        return explorer(stores, model=model)

    server = pn.serve({"regensus": app}, port=port, address=address, show=show,
                      threaded=threaded, websocket_origin=[f"{address}:{port}",
                                                           f"localhost:{port}"],
                      title="regensus", verbose=False)
    return server


def check_store_loaded(path, load):
    """A store's path, refused in one line if it is not a store, and read into the view's
    cache (so that the first page opens it as fast as the next)."""
    from .store import check_store

    p = check_store(path)
    load(p)
    return p


def url(address: str, port: int) -> str:
    """The app's address in a browser."""
    return f"http://{address}:{port}/regensus"


def free_port(address: str = "127.0.0.1") -> int:
    """A port free on ``address`` now (the operating system's pick)."""
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((address, 0))
        return int(s.getsockname()[1])
