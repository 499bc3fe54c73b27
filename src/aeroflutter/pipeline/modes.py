"""The modes of a case: computed from the wing, read from modal data, or of a system."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from aeroflutter.cases.modal_data import ModalData, read_modal_data
from aeroflutter.cases.wing import WingCase
from aeroflutter.errors import CaseError
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.pipeline.result import ModeEntry
from aeroflutter.structure.modes import Modes
from aeroflutter.structure.solve import ModeSelectionError, compute_modes

__all__ = [
    "case_mode_entries",
    "modal_data",
    "modes_entries",
    "system_mode_entries",
    "wing_modes",
]

_DOMINANT_SHARE = 0.8  # kinetic-energy share above which a mode takes its DOF's type


def wing_modes(case: WingCase) -> Modes:
    """The modes a wing case uses: ``bending_modes`` bending, then ``torsion_modes`` torsion."""
    if case.wing is None:
        raise CaseError("wing", "required key is missing (needed to compute modes)")
    try:
        return compute_modes(case.wing, case.structure)
    except ModeSelectionError as error:
        raise CaseError("structure.bending_modes", str(error)) from None
    except ValueError as error:
        raise CaseError("structure.method", str(error)) from None


def modal_data(case: WingCase) -> ModalData:
    """The modal data files of a ``method = "modal"`` case."""
    modes_file, shapes_file = case.structure.modes_file, case.structure.shapes_file
    if modes_file is None or shapes_file is None:
        raise CaseError("structure.modes_file", 'method = "modal" needs both data files')
    return read_modal_data(modes_file, shapes_file)


def modes_entries(modes: Modes) -> tuple[ModeEntry, ...]:
    """Entries of computed beam modes, in their order."""
    return tuple(
        ModeEntry(float(w), t, fam, float(gm))
        for w, t, fam, gm in zip(
            modes.frequency, modes.mode_type, modes.family, modes.generalized_mass, strict=True
        )
    )


def case_mode_entries(case: WingCase) -> tuple[tuple[ModeEntry, ...], Modes | None]:
    """The modes ``aeroflutter modes`` lists: computed (with the Modes) or modal data."""
    if case.structure.method == "modal":
        data = modal_data(case)
        entries = tuple(
            ModeEntry(float(w), t, None, float(m))
            for w, t, m in zip(data.frequency, data.mode_type, data.generalized_mass, strict=True)
        )
        return entries, None
    modes = wing_modes(case)
    return modes_entries(modes), modes


def system_mode_entries(system: GeneralizedSystem) -> tuple[ModeEntry, ...]:
    """In-vacuo modes of a generalized system, ascending.

    The type is the dominant generalized coordinate's (``system.dof_types``) when it holds
    more than 80 % of the modal kinetic energy, else ``"coupled"``.
    """
    lam, vectors = scipy.linalg.eigh(system.stiffness, system.mass)
    omega = np.sqrt(np.clip(lam, 0.0, None))
    share = vectors * (system.mass @ vectors)  # (dof, mode): phi_i (M phi)_i
    share = share / share.sum(axis=0, keepdims=True)
    entries = []
    for j in range(omega.size):
        dominant = int(np.argmax(share[:, j]))
        kind = system.dof_types[dominant] if share[dominant, j] > _DOMINANT_SHARE else "coupled"
        entries.append(ModeEntry(float(omega[j]), kind))
    return tuple(entries)
