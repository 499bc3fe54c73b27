"""Command line: ``aeroflutter run``, ``modes``, ``compare``, ``export``, ``cases``,
``sweep`` and ``reproduce``.

Exit codes: 0 success (also when no flutter is found in range), 2 invalid
input or arguments (one message on stderr naming the field, no traceback), 1 internal
failure, 130 a study stopped by Ctrl-C (``sweep``).

One module per concern: :mod:`~aeroflutter.cli.parser` (the arguments),
:mod:`~aeroflutter.cli.run` (``run``, ``modes``), :mod:`~aeroflutter.cli.nastran`
(``compare``, ``export``), :mod:`~aeroflutter.cli.library` (``cases``, ``reproduce``),
:mod:`aeroflutter.sweep.command` (``sweep``), :mod:`~aeroflutter.cli.paths` (what CASE
names) and :mod:`~aeroflutter.cli.output`.
"""

from __future__ import annotations

import sys
import traceback
import warnings
from collections.abc import Sequence

import numpy as np

from aeroflutter.cli.library import cases_command, reproduce_command
from aeroflutter.cli.nastran import compare_command, export_command
from aeroflutter.cli.output import EXIT_INPUT, EXIT_INTERNAL
from aeroflutter.cli.parser import build_parser as _parser
from aeroflutter.cli.run import modes_command, run_command
from aeroflutter.errors import AeroflutterWarning, CaseError, NumericalRangeError
from aeroflutter.resources import MEMORY_LIMIT_VARIABLE
from aeroflutter.sweep.command import sweep_command

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aeroflutter`` console script."""
    args = _parser().parse_args(argv)
    handlers = {
        "run": run_command,
        "modes": modes_command,
        "compare": compare_command,
        "export": export_command,
        "cases": cases_command,
        "reproduce": reproduce_command,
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
