"""Shared inputs of the structure tests."""

from __future__ import annotations

from aeroflutter.structure import WingProperties

# A uniform cantilever (consistent SI-like units): semi-span, m, I_alpha, EI, GJ
L, M, I_A, EI, GJ = 4.0, 12.0, 0.9, 2.0e5, 3.0e4


def contract_wing(**extra: float) -> WingProperties:
    """The uniform test wing, with optional extra per-length properties."""
    return WingProperties.uniform(
        semi_span=L,
        chord=1.0,
        mass_per_length=M,
        inertia_per_length=I_A,
        bending_stiffness=EI,
        torsional_stiffness=GJ,
        **extra,
    )
