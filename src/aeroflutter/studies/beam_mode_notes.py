"""One sentence per (beam, method, quantity) on the thesis's modal value versus ours:
templates filled from the computed values (:func:`aeroflutter.studies.data.fill`).

Each row's own fields: ``ours``, ``thesis``, ``reference``, ``thesis_vs_ours_pct``,
``ours_vs_exact_pct`` and ``thesis_vs_exact_pct`` (uniform beam: exact = eq. 3.71);
the study-wide ones are listed in :func:`aeroflutter.studies.beam_modes._extras`.
"""

from __future__ import annotations

__all__ = ["NOTES"]

NOTES: dict[tuple[str, str, str], str] = {
    ("uniform", "lumped-mass", "bending"): (
        "The thesis does not say where it lumps the segment masses; ours sit at segment "
        "mid-points ({ours_vs_exact_pct:.2f} % above exact at 10 segments), the thesis's "
        "value is {thesis_vs_exact_pct:.2f} % above."
    ),
    ("uniform", "lumped-mass", "torsion"): (
        "The thesis's {thesis:.2f} rad/s is {thesis_vs_exact_pct!m:.0f} % below exact and "
        "not reproducible from the stated inputs (a 1.0 m chord would give "
        "{uniform_lumped_torsion_chord_1m:.2f}), while the same mid-point lumping "
        "reproduces its tapered-beam lumped torsion to "
        "{tapered_lumped_mass_torsion_thesis_vs_ours_pct!m:.3f} %."
    ),
    ("uniform", "timoshenko", "bending"): (
        "Agrees; its f_w polynomial agrees with our fit to all printed digits."
    ),
    ("uniform", "timoshenko", "torsion"): (
        "The thesis's {thesis:.4f} rad/s is our Timoshenko second *bending* frequency "
        "({uniform_timoshenko_bending_2:.4f}): first torsion and second bending are "
        "{uniform_timoshenko_torsion_vs_bending_2_pct!m:.2f} % apart on this beam and the "
        "thesis reported the wrong mode of the pair."
    ),
    ("uniform", "euler-bernoulli", "bending"): (
        "The thesis's {thesis:.4f} is {thesis_vs_exact_pct:.1f} % above the exact eq. (3.71) "
        "value and its own Timoshenko result, though shear changes this "
        "L/h = {uniform_slenderness:.0f} beam by {uniform_shear_effect:.0e}; our "
        "Euler-Bernoulli model is {uniform_eb_vs_exact_bending:.0e} from exact at 200 "
        "elements (rotary inertia), so we read it as an error in the thesis's "
        "Euler-Bernoulli code."
    ),
    ("uniform", "euler-bernoulli", "torsion"): (
        "{thesis_vs_ours_pct!m:.2f} % below ours and the exact value; 200 linear torsion "
        "elements are within {uniform_eb_vs_exact_torsion:.0e} of exact, so the gap lies in "
        "the thesis's inputs or code (not stated)."
    ),
    ("uniform", "nastran", "bending"): (
        "A TET10 solid model of a 90:1 plate: the clamped root and partial anticlastic "
        "restraint stiffen it toward the plate form E/(1 - nu^2) "
        "({uniform_plate_bending:.2f} rad/s), which a beam model leaves out."
    ),
    ("uniform", "nastran", "torsion"): (
        "3-D solid versus St-Venant beam torsion with the approximate J of eq. (3.67); a "
        "{thesis_vs_ours_pct!m:.1f} % gap is within the mesh and section-model differences."
    ),
    ("tapered", "lumped-mass", "bending"): (
        "The lumping rule is not stated; ours (mid-point) is {tapered_lumped_vs_fe_pct:.2f} % "
        "above the FE value, the thesis's {tapered_thesis_lumped_vs_fe_pct:.1f} % above."
    ),
    ("tapered", "lumped-mass", "torsion"): (
        "Agrees: 10 segments lumped at their mid-points reproduce the thesis's value to "
        "{thesis_vs_ours_pct!m:.3f} %."
    ),
    ("tapered", "timoshenko", "bending"): (
        "Agrees; its f_w polynomial agrees with our fit to 4 digits."
    ),
    ("tapered", "timoshenko", "torsion"): (
        "Agrees within {thesis_vs_ours_pct!m:.2f} %; its f_theta polynomial agrees with our "
        "fit to 4 digits."
    ),
    ("tapered", "euler-bernoulli", "bending"): (
        "The thesis's {thesis:.4f} is {tapered_thesis_eb_vs_timoshenko_pct!m:.1f} % below its "
        "own Timoshenko {tapered_thesis_timoshenko_bending:.4f}, which cannot be (shear "
        "flexibility only lowers frequencies); ours has Euler-Bernoulli above Timoshenko by "
        "{tapered_eb_vs_timoshenko:.0e}."
    ),
    ("tapered", "euler-bernoulli", "torsion"): "Agrees within {thesis_vs_ours_pct!m:.2f} %.",
    ("tapered", "nastran", "bending"): (
        "{thesis_vs_ours_pct:.1f} % stiffer 3-D solid (clamped wide root, plate action), as "
        "for the uniform beam."
    ),
    ("tapered", "nastran", "torsion"): (
        "{thesis_vs_ours_pct:.1f} % above beam torsion, while the uniform beam's solid model "
        "was {uniform_nastran_torsion_thesis_vs_ours_pct!m:.1f} % below: beam theory does not "
        "explain it (warping restraint at the 1 m root is one candidate); reported as is."
    ),
}
