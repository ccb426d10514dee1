"""Convergence notes: a via-point missed by more than the tolerance in some runs is named,
with how many runs and by how much; one within tolerance everywhere is not."""
from pi2kcca.convergence import convergence_notes
from pi2kcca.summary import METHOD_LABELS

VIAS = [{"time": 0.15, "space": "cartesian"}, {"time": 0.23, "space": "cartesian"},
        {"time": 0.4, "space": "joint"}]
REPORT = {"via_tolerance_mm": 1.0, "via_tolerance_joint": 0.01}


def runs(method, errors):
    return [{"method": method, "via_errors": e} for e in errors]


def test_only_the_missed_via_points_get_a_note():
    per_run = (runs("pi2-cma", [[0.5, 48.0, 0.001], [0.9, 80.0, 0.02], [0.2, 0.8, 0.0]])
               + runs("pi2-kcca", [[0.5, 0.7, 0.0], [0.9, 0.6, 0.0], [0.2, 0.8, 0.0]]))
    notes = convergence_notes(per_run, VIAS, REPORT, 100, METHOD_LABELS)
    assert notes == [
        "Not converged after 100 updates: via-point 2 (0.23 s) is missed by more than 1 mm in "
        "2 of 3 PI²-CMA runs (48.00–80.00 mm).",
        "Not converged after 100 updates: via-point 3 (0.4 s) is missed by more than 0.01 joint units in "
        "1 of 3 PI²-CMA runs (0.02000 joint units).",
    ]


def test_several_methods_are_named_in_one_sentence_and_tolerance_is_configurable():
    per_run = runs("pi2", [[2.0, 0.0, 0.0]]) + runs("pi2-cma", [[3.0, 0.0, 0.0]])
    (note,) = convergence_notes(per_run, VIAS, REPORT, 1, METHOD_LABELS)
    assert note.endswith("in 1 of 1 PI² runs (2.000 mm) and 1 of 1 PI²-CMA runs (3.000 mm).")
    assert "after 1 update:" in note
    assert convergence_notes(per_run, VIAS, dict(REPORT, via_tolerance_mm=5.0), 1, METHOD_LABELS) == []
