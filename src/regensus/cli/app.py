"""``regensus app``: the design explorer in the browser."""

from __future__ import annotations

from ._common import path_type


def _cmd_app(args):
    from ..app import free_port, serve, url
    from ..app.store import check_store
    from ..io.errors import RegensusInputError

    stores = [check_store(s) for s in args.stores]
    if not 0 <= args.port <= 65535:
        raise RegensusInputError(f"--port {args.port}: a TCP port, 0 to 65535 (0: a free one)")
    port = args.port or free_port(args.address)
    print(f"regensus app: {url(args.address, port)} (Ctrl-C stops it)", flush=True)
    try:
        serve(stores, port=port, address=args.address, show=args.show)
    except OSError as exc:
        raise RegensusInputError(f"--port {port} on {args.address}: cannot listen there "
                                 f"({exc.strerror or exc}); give another port, or 0") from None
    except KeyboardInterrupt:  # the server may stop on Ctrl-C itself, or pass it on
        pass
    print("regensus app: stopped", flush=True)


def register(sub):
    """Add ``app`` to the ``regensus`` parser."""
    import argparse

    sp = sub.add_parser("app", help="the design explorer in the browser: a live model view "
                        "and the exploration stores")
    sp.add_argument("stores", nargs="*", metavar="STORE.zarr", type=path_type,
                    help="exploration stores (regensus explore run ... --out STORE.zarr)")
    sp.add_argument("--port", type=int, default=5006, help="the port (0: a free one)")
    sp.add_argument("--address", default="127.0.0.1",
                    help="the address to listen on (default 127.0.0.1: this machine only)")
    sp.add_argument("--show", action=argparse.BooleanOptionalAction, default=False,
                    help="open a browser on the app")
    sp.set_defaults(func=_cmd_app)
