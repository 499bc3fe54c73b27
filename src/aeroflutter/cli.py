"""Command line: ``aeroflutter run``, ``modes``, ``compare``, ``export``, ``cases``,
``sweep`` and ``reproduce``.

Exit codes: 0 success (also when no flutter is found in range), 2 invalid
input or arguments (one message on stderr naming the field, no traceback), 1 internal
failure.
"""

from __future__ import annotations

import argparse
import os
import sys
import textwrap
import traceback
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from aeroflutter import __version__
from aeroflutter.errors import AeroflutterWarning, CaseError, NumericalRangeError
from aeroflutter.flutter.registry import METHOD_ALIASES, canonical_method, method_names
from aeroflutter.report.json_text import strict_json
from aeroflutter.report.output_folder import check_output_folder, staged_output
from aeroflutter.resources import MEMORY_LIMIT_VARIABLE, check_memory, memory_limit
from aeroflutter.sweep.command import add_sweep_parser, sweep_command

__all__ = ["main"]

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"aeroflutter: error: {message}\n")


def _method(name: str) -> str:
    return canonical_method(name)  # "p-k" -> "pk"; argparse then checks the choices


_EPILOG = (
    "Exit codes: 0 success (also when no flutter is found in range), 2 invalid input "
    "or arguments, 1 internal failure."
)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="aeroflutter",
        description="Aeroelastic flutter analysis.",
        epilog=_EPILOG,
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
        epilog=_EPILOG,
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
        epilog=_EPILOG,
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
        epilog=_EPILOG,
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
        epilog=_EPILOG,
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
        epilog=_EPILOG,
    )
    cases.add_argument(
        "--copy",
        nargs=2,
        metavar=("NAME", "DIR"),
        help="write built-in case NAME and its data files into folder DIR (never overwrites)",
    )
    add_sweep_parser(sub, _EPILOG)
    rep = sub.add_parser(
        "reproduce",
        help="every thesis case, with references, into a report",
        description="Run every study of the thesis with its references into one report "
        "(report.html, report.md, results.json, plots).",
        epilog=_EPILOG,
    )
    rep.add_argument(
        "--out",
        type=Path,
        default=Path("aeroflutter-report"),
        help="output folder (default: ./aeroflutter-report)",
    )
    return parser


def _case_path(name: str) -> Path:
    """The case file ``name`` names: an existing path always, else a built-in case."""
    from aeroflutter.cases.library import builtin_case_names, builtin_case_path, is_reference_table

    path = Path(name)
    if path.exists():
        if is_reference_table(path):
            raise CaseError(
                "",
                f"{path} is a built-in reference table (published values the studies compare "
                "with), not a case file; `aeroflutter cases` lists the runnable cases",
            )
        return path
    builtin = builtin_case_path(name)
    if builtin is not None:
        return builtin
    raise CaseError(
        "", f"case file not found: {name}; built-in cases: {', '.join(builtin_case_names())}"
    )


DECK_SUFFIXES = (".bdf", ".dat", ".nas", ".blk", ".bulk")
"""File suffixes read as Nastran decks (anything else is a TOML case file)."""


def _is_deck(path: Path) -> bool:
    return path.suffix.lower() in DECK_SUFFIXES


def _run(args: argparse.Namespace) -> int:
    from aeroflutter.records.json_record import analysis_to_json, deck_to_json

    limit = memory_limit(args.memory_limit)
    if args.out is not None:
        check_output_folder(args.out)
    path = _case_path(args.case)
    if args.compare is not None:
        from aeroflutter.nastran.f06 import read_f06

        read_f06(args.compare)  # a bad F06 stops the run before anything is computed
    if _is_deck(path):
        from aeroflutter.nastran.deck import read_deck
        from aeroflutter.pipeline.deck import run_deck

        if args.method is not None:
            raise CaseError("--method", "a deck's FLUTTER card chooses the method")
        analyses = run_deck(read_deck(path))
        data = deck_to_json(analyses)
    else:
        from aeroflutter.cases.loader import load_case
        from aeroflutter.pipeline import run_case

        analyses = [run_case(load_case(path), method=args.method, memory_limit=limit)]
        data = analysis_to_json(analyses[0])
    if args.out is not None:
        _write_run_outputs(args.out, analyses, data)
    _emit(strict_json(data) if args.json else _run_summary(data))
    if args.compare is not None:
        out = None if args.out is None else args.out / "f06_comparison"
        text = _f06_comparisons(data, str(path), args.compare, args, out)
        print(text, file=sys.stderr if args.json else sys.stdout)
    return EXIT_OK


def _write_run_outputs(out: Path, analyses: Sequence[Any], data: dict[str, Any]) -> None:
    from aeroflutter.records.comparison import reference_checks
    from aeroflutter.records.determinant_map import determinant_map
    from aeroflutter.records.plot_data import vg_curves
    from aeroflutter.report.document import ReportSection, write_report
    from aeroflutter.report.plots import plot_vg_vf

    objects = data.get("analyses", [data])
    with staged_output(out) as stage:
        sections = []
        for number, (analysis, item) in enumerate(zip(analyses, objects, strict=True), start=1):
            figures: tuple[str, ...] = ()
            result = analysis.result
            if result.branches or result.flutter_points:
                determinant = (
                    determinant_map(analysis.system, result)
                    if result.method == "determinant"
                    else None
                )
                curves = vg_curves(result, determinant=determinant)
                name = "vg_vf.png" if len(objects) == 1 else f"vg_vf_{number}.png"
                plot_vg_vf(curves, stage / name, title=f"{item['name']}: {item['method']}")
                figures = (name,)
            given = item.get("reference") or {}  # the case's [reference], as the JSON states it
            rows = tuple(
                reference_checks(item["name"], given, item["critical"], item["divergence_speed"])
            )
            text = tuple(item["warnings"]) or ("No warnings.",)
            title = f"{item['method']} method" if len(objects) == 1 else item["name"]
            sections.append(ReportSection(title, text, rows, figures))
        write_report(stage, f"aeroflutter: {data['name']}", sections)
        (stage / "results.json").write_text(strict_json(data), encoding="utf-8")


def _run_summary(data: dict[str, Any]) -> str:
    from aeroflutter.report.terminal import run_summary

    return "\n\n".join(run_summary(item) for item in data.get("analyses", [data]))


def _modes(args: argparse.Namespace) -> int:
    from aeroflutter.cases.loader import load_case
    from aeroflutter.cases.wing import WingCase
    from aeroflutter.pipeline import case_mode_entries, structure_memory
    from aeroflutter.records.json_record import modes_to_json

    limit = memory_limit(args.memory_limit)
    if args.out is not None:
        check_output_folder(args.out)
    path = _case_path(args.case)
    if _is_deck(path):
        return _deck_modes(path, args)
    case = load_case(path)
    if not isinstance(case, WingCase):
        raise CaseError("kind", 'modes needs a wing case (kind = "wing")')
    check_memory(structure_memory(case), limit)
    entries, modes = case_mode_entries(case)
    data: dict[str, Any] = {"name": case.name, "modes": modes_to_json(entries)}
    if args.out is not None and modes is not None:
        from aeroflutter.report.mode_plots import plot_mode_shapes

        with staged_output(args.out) as stage:
            plot_mode_shapes(modes, stage / "mode_shapes.png")
            (stage / "modes.json").write_text(strict_json(data), encoding="utf-8")
    return _print_modes(data, args.json)


def _deck_modes(path: Path, args: argparse.Namespace) -> int:
    from aeroflutter.nastran.deck import read_deck
    from aeroflutter.pipeline.deck import deck_mode_entries, deck_modes
    from aeroflutter.records.json_record import modes_to_json

    deck = read_deck(path)
    data: dict[str, Any] = {
        "name": deck.title,
        "modes": modes_to_json(deck_mode_entries(deck_modes(deck))),
    }
    if args.out is not None:
        with staged_output(args.out) as stage:
            (stage / "modes.json").write_text(strict_json(data), encoding="utf-8")
    return _print_modes(data, args.json)


def _print_modes(data: dict[str, Any], as_json: bool) -> int:
    if as_json:
        _emit(strict_json(data))
    else:
        _emit(
            "\n".join(
                f"{m['type']:>9}  {m['frequency']:12.6g} rad/s  {m['frequency_hz']:12.6g} Hz"
                for m in data["modes"]
            )
        )
    return EXIT_OK


_RESULTS_LIMIT = 1 << 30


def _f06_comparisons(
    data: Any, source: str, f06_path: Path, args: argparse.Namespace, out: Path | None
) -> str:
    """Compare a results object with an F06 (each solution of a deck with its own
    condition); write comparison.md/json and the overlays into ``out`` when given (one
    folder per condition when there are several); return the terminal text."""
    from aeroflutter.nastran.f06 import read_f06
    from aeroflutter.records.f06_comparison import (
        compare_with_f06,
        results_object,
        select_analyses,
    )
    from aeroflutter.report.nastran_compare import comparison_text, write_comparison

    f06 = read_f06(f06_path)
    subcase, mach = getattr(args, "subcase", None), getattr(args, "mach", None)
    comparisons = [
        compare_with_f06(results_object(item, source), f06, subcase=sub, mach=m)
        for item, sub, m in select_analyses(data, f06, subcase, mach, source)
    ]
    if out is not None:
        with staged_output(out) as stage:
            for number, comparison in enumerate(comparisons, start=1):
                folder = stage if len(comparisons) == 1 else stage / f"condition_{number}"
                folder.mkdir(exist_ok=True)
                write_comparison(folder, comparison)
    return "\n\n".join(comparison_text(c) for c in comparisons)


def _compare(args: argparse.Namespace) -> int:
    import json

    from aeroflutter.files import read_text_file

    if args.out is not None:
        check_output_folder(args.out)
    path = Path(args.results)
    text = read_text_file(path, "", what="results file", limit=_RESULTS_LIMIT)
    try:
        data = json.loads(text)
    except ValueError as error:
        raise CaseError("", f"{path} is not JSON ({error})") from None
    _emit(_f06_comparisons(data, str(path), Path(args.f06), args, args.out))
    return EXIT_OK


def _export(args: argparse.Namespace) -> int:
    from aeroflutter.cases.loader import load_case
    from aeroflutter.nastran.export import export_notes, write_deck

    case = load_case(_case_path(args.case))
    path = write_deck(case, args.deck, force=args.force)
    for note in export_notes(case):
        print(f"aeroflutter: note: {note}", file=sys.stderr)
    _emit(f"wrote {path}")
    return EXIT_OK


def _emit(text: str) -> None:
    """Print to stdout; a reader that closed the pipe (``| head``) is not an error."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes at exit


def _cases(args: argparse.Namespace) -> int:
    from aeroflutter.cases.library import builtin_cases, copy_builtin_case

    if args.copy is not None:
        name, folder = args.copy
        written = copy_builtin_case(name, Path(folder))
        _emit("\n".join(f"wrote {path}" for path in written))
        return EXIT_OK
    lines = []
    indent = " " * 16
    for case in builtin_cases():
        lines.append(f"{case.name:<15} {case.description or case.title}")
        text = f"reference: {_reference_text(case.reference)}"
        lines += textwrap.wrap(text, 100, initial_indent=indent, subsequent_indent=indent + "  ")
    lines.append("")
    lines.append("run one: aeroflutter run NAME; copy one out: aeroflutter cases --copy NAME DIR")
    _emit("\n".join(lines))
    return EXIT_OK


def _reference_text(reference: dict[str, Any]) -> str:
    """A case's ``[reference]`` values on one line, e.g. "flutter speed 162 (Fung (1955)...)"."""
    labels = {
        "flutter_speed": "flutter speed {:g}",
        "flutter_frequency_hz": "{:g} Hz",
        "divergence_speed": "divergence speed {:g}",
    }
    values = [labels[k].format(reference[k]) for k in labels if reference.get(k) is not None]
    text = ", ".join(values)
    source = reference.get("source")
    if not text:
        return source or "none"
    return f"{text} ({source})" if source else text


def _reproduce(args: argparse.Namespace) -> int:
    from aeroflutter.pipeline.progress import progress_write
    from aeroflutter.report.document import comparison_table_text
    from aeroflutter.reproduce import reproduce

    with staged_output(args.out) as stage:  # checks --out before computing
        rows = reproduce(stage, progress=progress_write)  # lines on stderr, above the bar
    _emit(
        comparison_table_text(rows)
        + f"\n\nreport written to {args.out}/report.html (and report.md, results.json, plots)"
    )
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aeroflutter`` console script."""
    args = _parser().parse_args(argv)
    handlers = {
        "run": _run,
        "modes": _modes,
        "compare": _compare,
        "export": _export,
        "cases": _cases,
        "reproduce": _reproduce,
        "sweep": sweep_command,
    }
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", AeroflutterWarning)  # reported in the output
            warnings.simplefilter("ignore", RuntimeWarning)  # results are checked for finiteness
            return handlers[args.command](args)
    except CaseError as error:
        print(f"aeroflutter: error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except (NumericalRangeError, np.linalg.LinAlgError) as error:
        print(
            f"aeroflutter: error: the case cannot be solved in floating point ({error}); "
            "its numbers are each within bounds but too far apart together: check the "
            "magnitudes and units of the inputs",
            file=sys.stderr,
        )
        return EXIT_INPUT
    except MemoryError:
        print(
            "aeroflutter: error: out of memory; make the case smaller or lower "
            f"--memory-limit / {MEMORY_LIMIT_VARIABLE} so that it is refused up front",
            file=sys.stderr,
        )
        return EXIT_INPUT
    except Exception:  # noqa: BLE001 - report an internal failure with its traceback
        print("aeroflutter: internal error (please report):", file=sys.stderr)
        traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
