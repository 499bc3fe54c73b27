"""Errors and warnings raised by aeroflutter.

`CaseError` is what bad user input raises: it names the offending field, the value
received and the accepted range, which is what the CLI prints (exit code 2).
`AeroflutterWarning` flags numerical trouble (a p-k point that did not converge, an
ambiguous branch match, no flutter in range); solvers also record it in
``FlutterResult.warnings``.
"""

from __future__ import annotations

__all__ = ["MAGNITUDE_LIMIT", "AeroflutterWarning", "CaseError", "NumericalRangeError"]

MAGNITUDE_LIMIT = 1e20
"""Every number of a case is 0 or of magnitude in [1/MAGNITUDE_LIMIT, MAGNITUDE_LIMIT].

The bound holds in any consistent unit set (air density is about 1e-12 in mm-tonne-s,
a wing's bending stiffness about 1e16 in N mm^2) and keeps every product the producers
and solvers form (stiffness x length^4, speed^2 x density, ...) far from overflow."""


class CaseError(ValueError):
    """Invalid case input.

    Parameters
    ----------
    field : str
        Dotted path of the offending field, e.g. ``"section.elastic_axis"``.
    message : str
        What is wrong and the accepted range, e.g. ``"must be in [-1, 1], got 1.5"``.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


class NumericalRangeError(ValueError):
    """A model or system became non-finite or singular: the case's numbers are too far
    apart for floating point (each within its bounds, their combination not). The CLI
    reports it as invalid input (exit 2)."""


class AeroflutterWarning(UserWarning):
    """Numerical trouble that did not stop the analysis (recorded in results too)."""
