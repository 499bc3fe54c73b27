"""Read a SOL 145 Nastran deck into plain data: :func:`read_deck`.

The deck (with its INCLUDE files) is first scanned for cards aeroflutter does not read
(:mod:`aeroflutter.nastran.cards`): any such card stops the reading with one message that
lists them with their files and lines. pyNastran's BDF reader then reads and
cross-references the deck, and this module takes from it, with Nastran's meaning:

- the structure (:mod:`~aeroflutter.nastran.deck_structure`), with the SPC set, the
  METHOD (EIGR or EIGRL: the number of modes ND or the frequency range) and the PARAMs
  LMODES, LFREQ, HFREQ, WTMASS and COUPMASS;
- the aerodynamics (:mod:`~aeroflutter.nastran.deck_aero`): AERO, the CAERO1 panels,
  the splines, and the MKAERO1/MKAERO2 (Mach, k) pairs at which Nastran forms Qhh;
- the flutter requests: each subcase's FMETHOD, a FLUTTER card with its FLFACT sets of
  density ratios (times RHOREF), Mach numbers and reduced frequencies (K, KE) or
  velocities (PK, PKNL; a negative velocity only asks Nastran to print vectors), and the
  modal damping table TABDMP1 that SDAMP selects.
"""

from __future__ import annotations

import contextlib
import io
import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from aeroflutter.errors import CaseError
from aeroflutter.nastran.cards import unsupported_cards
from aeroflutter.nastran.deck_aero import (
    AeroFrame,
    AeroSurface,
    SplineSpec,
    aero_frame,
    aero_surfaces,
    splines,
)
from aeroflutter.nastran.deck_changes import apply_card_changes
from aeroflutter.nastran.deck_structure import frame_model
from aeroflutter.structure.frame_model import FrameModel

__all__ = ["FlutterRequest", "ModeRequest", "NastranDeck", "read_deck"]

FlutterMethod = Literal["K", "KE", "PK", "PKNL"]

IGNORED_PARAMS = frozenset(
    {"POST", "OPPHIPA", "GUSTAERO", "GRDPNT", "AUTOSPC", "PRTMAXIM", "OGEOM", "AUNITS",
     "NOCOMPS", "PRGPST", "SNORM", "MAXRATIO", "BAILOUT", "OPGTKG", "NEWSEQ"}
)  # fmt: skip
"""PARAMs that change only Nastran's output or bookkeeping, not the flutter answer."""
READ_PARAMS = frozenset({"LMODES", "LFREQ", "HFREQ", "WTMASS", "COUPMASS"})


@dataclass(frozen=True, slots=True)
class ModeRequest:
    """Which normal modes the flutter analysis uses: the eigenvalue card's count ND (or
    all in its range F1..F2, Hz), then the case control's MODESELECT set (mode numbers,
    1-based), or PARAM LMODES (the lowest n), or LFREQ..HFREQ (Hz).

    An LMODES above ND does not add eigenvectors: Nastran fills the basis up with residual
    vectors (static corrections), and so does
    :func:`~aeroflutter.pipeline.deck.deck_modes`; :meth:`used` then keeps the lowest
    LMODES of the eigenvectors and residual vectors (:attr:`residual` says whether to compute
    them)."""

    count: int | None
    low_hz: float | None
    high_hz: float | None
    lmodes: int | None
    lfreq: float | None
    hfreq: float | None
    selected: tuple[int, ...] = ()

    def used(self, frequencies_hz: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which of the computed modes (sorted by frequency) the flutter analysis uses."""
        f = np.asarray(frequencies_hz, dtype=float)
        keep = np.ones(f.size, dtype=bool)
        if self.selected:
            keep = np.isin(np.arange(1, f.size + 1), self.selected)
        elif self.lmodes:
            keep &= np.arange(f.size) < self.lmodes
        elif self.lfreq is not None or self.hfreq is not None:
            keep &= (f >= (self.lfreq or -np.inf)) & (f <= (self.hfreq or np.inf))
        return keep

    @property
    def residual(self) -> bool:
        """Whether LMODES asks for more modes than the ND eigenvectors (residual vectors)."""
        return bool(self.lmodes and self.count and self.lmodes > self.count)

    @property
    def to_compute(self) -> int | None:
        """How many modes to compute (None: every mode in the range)."""
        if self.selected:
            return max(max(self.selected), self.count or 0)
        if self.lmodes:
            return min(self.lmodes, self.count or self.lmodes)
        return self.count


@dataclass(frozen=True, slots=True)
class FlutterRequest:
    """One subcase's FLUTTER card with its FLFACT values resolved.

    ``densities`` are absolute (density ratio times RHOREF). ``values`` are reduced
    frequencies (K, KE) or velocities (PK, PKNL; absolute values, unique, sorted). For
    PK every combination of density, Mach and velocity is solved (Nastran's loops); for
    PKNL the three lists are matched point by point. ``modal_damping``: the TABDMP1
    (frequency Hz, g) pairs SDAMP selects, or None.
    """

    subcase: int
    sid: int
    method: FlutterMethod
    densities: tuple[float, ...]
    machs: tuple[float, ...]
    values: tuple[float, ...]
    modal_damping: tuple[tuple[float, float], ...] | None


@dataclass(frozen=True, slots=True, eq=False)
class NastranDeck:
    """A SOL 145 deck read into plain data (see the module docstring)."""

    path: Path
    title: str
    frame: FrameModel
    modes: ModeRequest
    aero: AeroFrame
    surfaces: tuple[AeroSurface, ...]
    splines: tuple[SplineSpec, ...]
    mkaero: tuple[tuple[float, float], ...]
    requests: tuple[FlutterRequest, ...]
    notes: tuple[str, ...]

    def reduced_frequencies(self, mach: float) -> tuple[float, ...]:
        """The MKAERO k values at the Mach number nearest ``mach`` (sorted, unique)."""
        machs = np.array(sorted({m for m, _ in self.mkaero}))
        nearest = machs[np.argmin(np.abs(machs - mach))]
        return tuple(sorted({k for m, k in self.mkaero if m == nearest}))


def _refuse_unsupported(path: Path) -> None:
    cards = unsupported_cards(path)
    if not cards:
        return
    names = sorted({c.name for c in cards})
    where = "; ".join(f"{c.name} ({c.file.name} line {c.line})" for c in cards[:20])
    more = f"; and {len(cards) - 20} more" if len(cards) > 20 else ""
    raise CaseError(
        "deck",
        f"{path.name}: aeroflutter does not read the card{'s' if len(names) > 1 else ''} "
        f"{', '.join(names)}: {where}{more}. The cards it reads are listed in docs/nastran.md",
    )


def _pynastran_model(path: Path) -> Any:
    try:
        from pyNastran.bdf.bdf import BDF
    except ImportError:
        raise CaseError(
            "deck", "reading Nastran decks needs pyNastran: pip install 'aeroflutter[nastran]'"
        ) from None
    model = BDF(debug=None)
    model.log.level = "error"
    cwd = os.getcwd()
    try:  # pyNastran resolves INCLUDE paths from the working directory
        os.chdir(path.parent)
        with contextlib.redirect_stdout(io.StringIO()):
            model.read_bdf(path.name, xref=True, punch=False)
    except CaseError:
        raise
    except Exception as error:  # pyNastran raises many kinds on a malformed deck
        message = str(error).strip().splitlines()
        raise CaseError("deck", f"{path.name}: pyNastran cannot read it: {message[:1]}") from None
    finally:
        os.chdir(cwd)
    return model


def _param(model: Any, name: str, default: Any) -> Any:
    card = model.params.get(name)
    return default if card is None else card.values[0]


def _check_params(model: Any) -> list[str]:
    unknown = sorted(set(model.params) - IGNORED_PARAMS - READ_PARAMS)
    if unknown:
        raise CaseError(
            "PARAM",
            f"aeroflutter does not read PARAM {', '.join(unknown)}; it reads "
            f"{', '.join(sorted(READ_PARAMS))} and ignores output-only PARAMs",
        )
    ignored = sorted(set(model.params) & IGNORED_PARAMS)
    return [f"PARAM {', '.join(ignored)} only change Nastran's output: ignored"] if ignored else []


def _subcase_value(subcase: Any, name: str) -> int | None:
    try:
        value = subcase.get_parameter(name)[0]
    except KeyError:  # not in this subcase (pyNastran's has_parameter also knows aliases)
        return None
    try:
        return int(value)
    except (TypeError, ValueError):
        raise CaseError(
            name, f"the case control's {name} must be a set number, got {value!r}"
        ) from None


def _mode_selection(subcase: Any, base: Any) -> tuple[int, ...]:
    """The mode numbers of the case control's MODESELECT = n (a SET n of mode numbers)."""
    set_id = _global_or(subcase, base, "MODESELECT")
    if set_id is None:
        return ()
    for holder in (subcase, base):
        entry = holder.params.get(f"SET {set_id}")
        if entry is not None:
            modes = tuple(int(m) for m in entry[0])
            if not modes or min(modes) < 1:
                raise CaseError("MODESELECT", f"SET {set_id} must list mode numbers >= 1")
            return modes
    raise CaseError("MODESELECT", f"MODESELECT = {set_id} needs a case-control SET {set_id}")


def _mode_request(model: Any, method_id: int | None) -> ModeRequest:
    if method_id is None or method_id not in model.methods:
        raise CaseError("METHOD", f"the case control's METHOD = {method_id} needs an EIGR/EIGRL")
    card = model.methods[method_id]
    if card.type == "EIGRL":
        low, high, count = card.v1, card.v2, card.nd
    else:
        low, high, count = card.f1, card.f2, card.nd
    lmodes = int(_param(model, "LMODES", 0) or 0)
    lfreq = model.params["LFREQ"].values[0] if "LFREQ" in model.params else None
    hfreq = model.params["HFREQ"].values[0] if "HFREQ" in model.params else None
    return ModeRequest(
        count=int(count) if count else None,
        low_hz=float(low) if low is not None else None,
        high_hz=float(high) if high else None,
        lmodes=lmodes or None,
        lfreq=lfreq,
        hfreq=hfreq,
    )


def _flfact(model: Any, sid: int, what: str) -> NDArray[np.float64]:
    card = model.flfacts.get(sid)
    if card is None:
        raise CaseError("FLUTTER", f"its {what} set FLFACT {sid} is not in the deck")
    try:
        values = np.asarray(card.factors, dtype=float)
    except (TypeError, ValueError):
        raise CaseError(f"FLFACT {sid}", "values must be numbers") from None
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise CaseError(f"FLFACT {sid}", f"needs one or more finite values, got {card.factors}")
    return values


def _flutter_request(model: Any, subcase_id: int, sid: int, frame: AeroFrame) -> FlutterRequest:
    card = model.flutters.get(sid)
    if card is None:
        raise CaseError("FMETHOD", f"subcase {subcase_id} selects FLUTTER {sid}, not in the deck")
    method = str(card.method).upper()
    if method not in ("K", "KE", "PK", "PKNL"):
        raise CaseError(f"FLUTTER {sid}", f"method must be K, KE, PK or PKNL, got {method}")
    densities = _flfact(model, _id(card.density), "density") * frame.reference_density
    machs = _flfact(model, _id(card.mach), "Mach")
    values = _flfact(model, _id(card.reduced_freq_velocity), "k or velocity")
    if method == "PKNL":
        if not densities.size == machs.size == values.size:
            raise CaseError(
                f"FLUTTER {sid}", "PKNL needs as many densities, Mach numbers and velocities"
            )
        triples = sorted({(abs(v), d, m) for v, d, m in zip(values, densities, machs, strict=True)})
        values = np.array([t[0] for t in triples])
        densities = np.array([t[1] for t in triples])
        machs = np.array([t[2] for t in triples])
    elif method in ("PK",):
        values = np.unique(np.abs(values))
    else:
        values = np.unique(values)
        if np.any(values <= 0):
            raise CaseError(f"FLFACT {_id(card.reduced_freq_velocity)}", "k values must be > 0")
    if np.any(densities <= 0) or np.any(machs < 0) or np.any(machs >= 1):
        raise CaseError(
            f"FLUTTER {sid}", "densities must be > 0 and Mach numbers in [0, 1) (subsonic)"
        )
    subcase = model.case_control_deck.subcases[subcase_id]
    sdamp = _subcase_value(subcase, "SDAMP")
    damping = None
    if sdamp is not None:
        table = model.tables_sdamping.get(sdamp)
        if table is None:
            raise CaseError("SDAMP", f"TABDMP1 {sdamp} is not in the deck")
        if str(table.Type).upper() not in ("G", "CRIT"):
            raise CaseError(f"TABDMP1 {sdamp}", f"TYPE must be G or CRIT, got {table.Type}")
        factor = 2.0 if str(table.Type).upper() == "CRIT" else 1.0  # g = 2 zeta
        damping = tuple(
            (float(f), factor * float(g)) for f, g in zip(table.x, table.y, strict=True)
        )
    unique = dict.fromkeys  # keep order, drop repeats (PKNL keeps its matched lists)
    return FlutterRequest(
        subcase=subcase_id,
        sid=sid,
        method=method,  # type: ignore[arg-type]
        densities=tuple(float(d) for d in (densities if method == "PKNL" else unique(densities))),
        machs=tuple(float(m) for m in (machs if method == "PKNL" else unique(machs))),
        values=tuple(float(v) for v in values),
        modal_damping=damping,
    )


def _id(value: Any) -> int:
    return int(value if not hasattr(value, "sid") else value.sid)


def _mkaero(model: Any) -> tuple[tuple[float, float], ...]:
    pairs: list[tuple[float, float]] = []
    for card in model.mkaeros:
        if card.type == "MKAERO1":
            pairs += [(float(m), float(k)) for m in card.machs for k in card.reduced_freqs]
        else:
            pairs += [
                (float(m), float(k)) for m, k in zip(card.machs, card.reduced_freqs, strict=True)
            ]
    if not pairs:
        raise CaseError("MKAERO1", "a flutter solution needs MKAERO1 or MKAERO2 (Mach, k) pairs")
    bad = [(m, k) for m, k in pairs if not (0.0 <= m < 1.0 and np.isfinite(k) and k >= 0.0)]
    if bad:
        raise CaseError(
            "MKAERO1", f"Mach numbers must be in [0, 1) and k finite and >= 0, got {bad[0]}"
        )
    return tuple(sorted(set(pairs)))


def _global_or(subcase: Any, base: Any, name: str) -> int | None:
    value = _subcase_value(subcase, name)
    return value if value is not None else _subcase_value(base, name)


def _check_off_the_ground(surfaces: tuple[AeroSurface, ...], flag: int) -> None:
    """SYMXY's image plane, z = 0 of the aerodynamic frame: no panel may touch it."""
    for s in surfaces:
        z = np.array([s.leading_edge_1[2], s.leading_edge_4[2]])
        scale = 1e-9 * max(float(np.max(np.abs([*s.leading_edge_1, *s.leading_edge_4]))), 1.0)
        if (z.max() > scale and z.min() < -scale) or np.all(np.abs(z) <= scale):
            raise CaseError(
                "AERO",
                f"SYMXY = {flag:+d}: CAERO1 {s.eid} lies in or crosses the image "
                "plane z = 0 of the aerodynamic frame (ACSID); the panels must lie off it",
            )


def read_deck(path: Path, changes: Sequence[tuple[str, Any]] = ()) -> NastranDeck:
    """Read the SOL 145 deck at ``path`` (see the module docstring), with ``changes`` to
    its card fields (:func:`~aeroflutter.nastran.deck_changes.apply_card_changes`) made
    before anything is read from it.

    Raises
    ------
    CaseError
        A card aeroflutter does not read (all of them listed, with file and line), a
        deck pyNastran cannot read, or a card whose values aeroflutter cannot model
        (naming the card and its id).
    """
    path = Path(path)
    _refuse_unsupported(path)
    model = _pynastran_model(path)
    apply_card_changes(model, changes)
    if model.sol not in (145, None):
        raise CaseError(
            "SOL", f"aeroflutter runs SOL 145 (flutter) decks, this one is SOL {model.sol}"
        )
    notes = _check_params(model)
    deck = model.case_control_deck
    if deck is None:
        raise CaseError("CEND", "the deck has no case control (METHOD, FMETHOD, SPC)")
    base = deck.subcases[0]
    subcase_ids = [i for i in sorted(deck.subcases) if i != 0] or [0]
    frame = aero_frame(model)
    if frame.symmetry_xy not in (-1, 0, 1):
        raise CaseError("AERO", f"SYMXY must be -1, 0 or +1, got {frame.symmetry_xy}")
    requests = []
    for i in subcase_ids:
        fmethod = _global_or(deck.subcases[i], base, "FMETHOD")
        if fmethod is not None:
            requests.append(_flutter_request(model, i, fmethod, frame))
    if not requests:
        raise CaseError("FMETHOD", "no subcase selects a FLUTTER card (FMETHOD)")
    first = deck.subcases[subcase_ids[0]]
    spc = _global_or(first, base, "SPC")
    method = _global_or(first, base, "METHOD")
    modes = replace(_mode_request(model, method), selected=_mode_selection(first, base))
    try:
        wtmass = float(_param(model, "WTMASS", 1.0))
    except (TypeError, ValueError):
        raise CaseError("PARAM WTMASS", "must be a number") from None
    coupled = int(_param(model, "COUPMASS", -1)) > 0
    surfaces = aero_surfaces(model, frame)
    if not surfaces:
        raise CaseError("CAERO1", "a flutter solution needs at least one CAERO1 panel")
    if frame.symmetry_xy != 0:
        _check_off_the_ground(surfaces, frame.symmetry_xy)
    try:
        title = " ".join(str(base.get_parameter("TITLE")[0]).split())
    except KeyError:  # no TITLE (pyNastran's has_parameter also matches SUBTITLE)
        title = ""
    return NastranDeck(
        path=path,
        title=title or path.stem,
        frame=frame_model(model, spc_id=spc, wtmass=wtmass, coupled_mass=coupled),
        modes=modes,
        aero=frame,
        surfaces=surfaces,
        splines=splines(model, surfaces),
        mkaero=_mkaero(model),
        requests=tuple(requests),
        notes=tuple(notes),
    )
