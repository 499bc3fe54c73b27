"""Errors of the doublet-lattice subpackage: all are ``ValueError`` subclasses.

The kernels, grids and influence matrices know nothing of case files: bad arguments raise
:class:`DLMInputError`, which names the offending *parameter* (``"mach"``,
``"chordwise_boxes"``, ...). The code that builds a lattice from a case maps that name to
the case field and raises :class:`aeroflutter.errors.CaseError` itself.
"""

from __future__ import annotations

__all__ = ["DLMInputError", "ReducedFrequencyRangeError"]


class DLMInputError(ValueError):
    """An argument of a grid, kernel or AIC function is out of range.

    Parameters
    ----------
    parameter : str
        Name of the offending argument, e.g. ``"mach"`` or ``"root_chord"``.
    message : str
        What is wrong and the accepted range, e.g. ``"must be in [0, 1) (subsonic), got 1.0"``.

    ``str(error)`` is ``"<parameter>: <message>"``.
    """

    def __init__(self, parameter: str, message: str) -> None:
        self.parameter = parameter
        self.message = message
        super().__init__(f"{parameter}: {message}")


class ReducedFrequencyRangeError(ValueError):
    """A solver asked for the aerodynamics above the Qhh table's extension limit
    (:attr:`~aeroflutter.aero.dlm.ReducedFrequencyTable.extension_limit`)."""
