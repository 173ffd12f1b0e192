"""The formats command: the input file formats, each with a minimal valid example."""

from __future__ import annotations

from ..io.errors import RegensusInputError
from ._common import JSON_HELP, emit


def _cmd_formats(args):
    from ..output.formats import FORMATS

    if args.name is None:
        if args.example:
            raise RegensusInputError("formats --example needs a format name: "
                                     + ", ".join(FORMATS))
        width = max(len(n) for n in FORMATS)
        lines = ["input file formats (regensus formats NAME for the keys or columns and an "
                 "example):"]
        lines += [f"  {f.name:{width}s}  {f.title}; read by {f.used_by}"
                  for f in FORMATS.values()]
        emit(args, {n: {"title": f.title, "used_by": f.used_by, "suffix": f.suffix}
                    for n, f in FORMATS.items()}, "\n".join(lines))
        return
    fmt = FORMATS[args.name]
    if args.example:
        print(fmt.example.strip("\n"))
        return
    emit(args, {"name": fmt.name, "title": fmt.title, "used_by": fmt.used_by,
                "suffix": fmt.suffix, "description": " ".join(fmt.description.split()),
                "example": fmt.example.strip("\n"), "shipped": fmt.shipped}, fmt.text())


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    from ..output.formats import FORMATS

    sp = sub.add_parser("formats", help="the input file formats, each with a minimal example")
    sp.add_argument("name", nargs="?", choices=list(FORMATS),
                    help="the format to describe (all, listed, when omitted)")
    sp.add_argument("--example", action="store_true",
                    help="print only the minimal example, e.g. to start a file from it")
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_formats)
