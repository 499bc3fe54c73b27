"""The argument parser of every command (``aeroflutter --help``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import NoReturn

from aeroflutter import __version__
from aeroflutter.cli.output import EXIT_INPUT
from aeroflutter.flutter.registry import METHOD_ALIASES, canonical_method, method_names
from aeroflutter.resources import MEMORY_LIMIT_VARIABLE
from aeroflutter.sweep.command import add_sweep_parser

__all__ = ["EPILOG", "build_parser"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"aeroflutter: error: {message}\n")


def _method(name: str) -> str:
    return canonical_method(name)  # "p-k" -> "pk"; argparse then checks the choices


EPILOG = (
    "Exit codes: 0 success (also when no flutter is found in range), 2 invalid input "
    "or arguments, 1 internal failure."
)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="aeroflutter",
        description="Aeroelastic flutter analysis.",
        epilog=EPILOG,
    )
    parser.add_argument(
        "--version",
        action="version",
        version=f"aeroflutter {__version__}",
        help="print the version",
    )
    sub = parser.add_subparsers(
        dest="command", required=True, parser_class=_Parser, metavar="COMMAND", help="one of:"
    )
    case_help = "case file (TOML), or the name of a built-in case (see `aeroflutter cases`)"
    run = sub.add_parser(
        "run",
        help="solve one case file, Nastran deck or built-in case",
        description="Solve one case (a TOML case file or a built-in case's name) and print "
        "its flutter and divergence speeds.",
        epilog=EPILOG,
    )
    run.add_argument("case", help=f"{case_help}, or a SOL 145 Nastran deck (.bdf, .dat, .nas)")
    run.add_argument("--json", action="store_true", help="print the result as JSON on stdout")
    run.add_argument(
        "--compare",
        type=Path,
        metavar="RUN.f06",
        help="compare with MSC Nastran's F06 of the same model (modes, crossings, curves); "
        "with --out, the overlays go to OUT/f06_comparison",
    )
    run.add_argument("--out", type=Path, help="write plots, results.json and reports here")
    aliases = ", ".join(f"{a} = {n}" for a, n in METHOD_ALIASES.items())
    run.add_argument(
        "--method",
        type=_method,
        choices=method_names(),
        help=f"override [solver] method: one of {', '.join(method_names())} ({aliases})",
    )
    modes = sub.add_parser(
        "modes",
        help="modal analysis of a wing case or a Nastran deck",
        description="In-vacuo modes of a wing case (a TOML case file or a built-in wing "
        "case's name): type and frequency of each.",
        epilog=EPILOG,
    )
    modes.add_argument("case", help=f"wing {case_help}, or a Nastran deck (.bdf)")
    modes.add_argument("--json", action="store_true", help="print the modes as JSON on stdout")
    modes.add_argument("--out", type=Path, help="write mode_shapes.png and modes.json here")
    export = sub.add_parser(
        "export",
        help="write a beam wing case as a Nastran SOL 145 deck",
        description="Write a beam wing case (a TOML case file or a built-in wing case's "
        "name) as an MSC Nastran SOL 145 flutter deck: CBAR beam, CONM2 masses, CAERO1 "
        "doublet lattice, SPLINE2, the case's flutter method (docs/cli.md).",
        epilog=EPILOG,
    )
    export.add_argument("case", help=f"beam wing {case_help}")
    export.add_argument("deck", type=Path, help="the deck file to write (e.g. wing.bdf)")
    export.add_argument(
        "--force",
        action="store_true",
        help="overwrite DECK even if aeroflutter did not write it",
    )
    for command in (run, modes):
        command.add_argument(
            "--memory-limit",
            metavar="SIZE",
            help=f"refuse cases estimated to need more memory, e.g. 4G (default: "
            f"${MEMORY_LIMIT_VARIABLE}, else half the machine's memory)",
        )
    compare = sub.add_parser(
        "compare",
        help="aeroflutter's results beside a Nastran F06",
        description="Compare the results of `aeroflutter run --json` (or the results.json "
        "of `run --out`) with the FLUTTER SUMMARY and real eigenvalue tables of a Nastran "
        "F06: modes, flutter onsets and the V-g / V-f curves side by side.",
        epilog=EPILOG,
    )
    compare.add_argument(
        "results",
        metavar="RESULTS.json",
        help="aeroflutter results JSON (what run --json prints, or run --out's results.json)",
    )
    compare.add_argument(
        "f06", metavar="RUN.f06", help="Nastran F06 file of a flutter solution (SOL 145)"
    )
    compare.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="write comparison.md, comparison.json, vg_overlay.png and vf_overlay.png here",
    )
    compare.add_argument(
        "--subcase",
        type=int,
        metavar="N",
        help="compare with this subcase of the F06 (default: the first flight condition)",
    )
    compare.add_argument(
        "--mach",
        type=float,
        metavar="M",
        help="compare with the FLUTTER SUMMARY tables of this Mach number",
    )
    cases = sub.add_parser(
        "cases",
        help="list the built-in cases, or copy one out",
        description="List the built-in cases with their reference values, or write one "
        "(with its data files) into a folder as a starting point.",
        epilog=EPILOG,
    )
    cases.add_argument(
        "--copy",
        nargs=2,
        metavar=("NAME", "DIR"),
        help="write built-in case NAME and its data files into folder DIR (never overwrites)",
    )
    add_sweep_parser(sub, EPILOG)
    rep = sub.add_parser(
        "reproduce",
        help="every thesis case, with references, into a report",
        description="Run every study of the thesis with its references into one report "
        "(report.html, report.md, results.json, plots).",
        epilog=EPILOG,
    )
    rep.add_argument(
        "--out",
        type=Path,
        default=Path("aeroflutter-report"),
        help="output folder (default: ./aeroflutter-report)",
    )
    return parser
