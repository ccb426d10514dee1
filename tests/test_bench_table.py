"""The benchmark orchestrator's parsing and table building (bench/table.py, bench/rows.py,
bench/readme_table.py) on synthetic case output: no time is measured or asserted here."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

import readme_table  # noqa: E402
import rows  # noqa: E402
from table import (Peer, Quoted, Row, at_most, faster_than, format_seconds, main_table,  # noqa: E402
                   other_cases_table, parse_listing, parse_output, row_cells, summarise, within)


def test_parse_output_reads_every_protocol_line_and_ignores_the_rest():
    out = parse_output("# a comment\nVERSION pin 4.1.0\nINFO rank 17\nROW fk.cpp 5.5e-07  # UR5 fk\n"
                       "MISSING fk.ikpy ikpy does not import\nchecksum 12.5\n")
    assert out.rows == {"fk.cpp": 5.5e-07}
    assert out.missing == {"fk.ikpy": "ikpy does not import"}
    assert out.versions == {"pin": "4.1.0"}
    assert out.info == ["rank 17"]


def test_parse_output_rejects_a_row_whose_time_is_not_a_number():
    with pytest.raises(ValueError, match="not a number"):
        parse_output("ROW fk.cpp fast\n")


def test_parse_listing_splits_id_from_description():
    assert parse_listing("a.cpp first case, s per call\n\nb.python second\n") == {
        "a.cpp": "first case, s per call", "b.python": "second"}


def test_summary_is_min_and_median_of_the_rounds_that_measured():
    s = summarise([3.0, 1.0, 2.0, 10.0], rounds=5, problem="failed (exit 1)")
    assert (s.minimum, s.median, s.measured, s.rounds) == (1.0, 2.5, 4, 5)
    assert summarise([], rounds=3, problem="missing (no pin)").median is None


@pytest.mark.parametrize("seconds, text", [(5.38e-5, "53.8 µs"), (5.1e-7, "0.51 µs"), (4.8e-3, "4.80 ms"),
                                            (0.137, "137 ms"), (2.5, "2.50 s"), (9.9996e-4, "1.00 ms")])
def test_format_seconds_keeps_three_figures_in_the_unit_that_fits(seconds, text):
    assert format_seconds(seconds) == text


def test_row_cells_give_ratios_of_medians_and_target_verdicts():
    summaries = {"w.cpp": summarise([1e-3, 2e-3, 3e-3], 3), "w.peer": summarise([4e-3, 4e-3, 5e-3], 3),
                 "w.slow": summarise([1e-3], 3, "failed (exit 1)")}
    row = Row("work", "w.cpp", (Peer("peer", "w.peer"), Peer("slow", "w.slow"), Quoted("far", 4e-2),
                                Peer("absent", "w.absent")),
              (at_most(1e-3), faster_than(2, "w.peer", "peer"), within(1.5, "w.slow", "slow")))
    work, ours, peers, ratios, targets = row_cells(row, summaries)
    assert ours == "2.00 ms (min 1.00)"
    assert peers == ("peer 4.00 ms (min 4.00); slow 1.00 ms (min 1.00) (1 of 3 rounds); far 40.0 ms†; "
                     "absent not in this run")
    # 4 / 2, 1 / 2 (pi2kcca slower: bold), 40 / 2 quoted, no figure
    assert ratios == "2.00; **0.50**; 20.0†; —"
    assert targets == "≤ 1 ms: **missed**; ≥ 2 × faster than peer: met; ≤ 1.5 × slow: **missed**"


def test_a_factor_of_one_reads_as_no_slower_and_checks_both_ways():
    summaries = {"w.cpp": summarise([1e-3], 1), "w.peer": summarise([2e-3], 1)}
    for target in (within(1, "w.peer", "peer"), faster_than(1, "w.peer", "peer")):
        assert target.text == "no slower than peer"
        assert target.check("w.cpp", {"w.cpp": 1e-3, "w.peer": 2e-3}) is True
        assert target.check("w.cpp", {"w.cpp": 3e-3, "w.peer": 2e-3}) is False
    assert row_cells(Row("work", "w.cpp", targets=(within(1, "w.peer", "peer"),)), summaries)[4] == \
        "no slower than peer: met"


def test_a_missing_peer_shows_why_and_leaves_no_ratio():
    summaries = {"w.cpp": summarise([1e-3], 1), "w.peer": summarise([], 1, "missing (mvlearn does not import)")}
    cells = row_cells(Row("work", "w.cpp", (Peer("mvlearn", "w.peer"),), (faster_than(5, "w.peer", "mvlearn"),)),
                      summaries)
    assert cells[2:] == ["mvlearn missing (mvlearn does not import)", "—", "≥ 5 × faster than mvlearn: —"]


def test_cases_no_row_names_go_to_the_other_table():
    summaries = {"w.cpp": summarise([1e-3], 1), "w.peer": summarise([2e-3], 1), "extra.cpp": summarise([3e-6], 1)}
    table_rows = [Row("work", "w.cpp", (Peer("peer", "w.peer"),))]
    others = other_cases_table(table_rows, summaries, {"extra.cpp": "an extra case"})
    assert others.splitlines()[2] == "| extra.cpp | an extra case | 3.00 µs (min 3.00) |"
    assert len(others.splitlines()) == 3
    assert main_table(table_rows, summaries).count("\n") == 2


def test_every_row_of_the_real_table_renders_without_any_measurement():
    cells = [row_cells(row, {}) for row in rows.ROWS]
    assert all(len(c) == 5 for c in cells)
    ours = [row.ours for row in rows.ROWS]
    assert len(set(ours)) == len(ours)


def test_splice_replaces_everything_between_the_markers():
    readme = f"# T\n\nbefore\n{readme_table.BEGIN}\n| old | 132 ms |\n{readme_table.END}\nafter\n"
    new = readme_table.splice(readme, "| new | 1 ms |\n")
    assert new == f"# T\n\nbefore\n{readme_table.BEGIN}\n| new | 1 ms |\n{readme_table.END}\nafter\n"
    assert readme_table.splice(new, "| new | 1 ms |") == new


@pytest.mark.parametrize("readme", ["no markers", f"{readme_table.END}\n{readme_table.BEGIN}\n",
                                    f"{readme_table.BEGIN}\n{readme_table.BEGIN}\n{readme_table.END}"])
def test_splice_refuses_a_readme_without_one_ordered_pair_of_markers(readme):
    with pytest.raises(ValueError):
        readme_table.splice(readme, "| t |")


def test_render_shows_the_rows_a_selected_run_measured_with_its_load_and_versions():
    import interleave

    samples = {"fk.python": [{"seconds": 1e-6, "versions": {}}, {"seconds": 3e-6, "versions": {}}],
               "fk.pinocchio": [{"seconds": 2e-6, "versions": {"pin": "4.1.0"}},
                                {"missing": "pinocchio does not import"}]}
    run = {"date": "2026-01-01 00:00 UTC", "commit": "abc", "machine": "2 cores", "rounds": 2,
           "only": ["fk.*"], "descriptions": {}, "samples": samples, "orders": [], "loads": [0.5, 1.5]}
    text = interleave.render(run)
    assert "2 interleaved rounds" in text and "load average (1 min) 0.50–1.50" in text
    table_lines = [line for line in text.splitlines() if line.startswith("| UR5")]
    assert len(table_lines) == 2  # the rows naming fk.python or fk.pinocchio, no other
    assert "| 2.00 µs (min 1.00) | Pinocchio 2.00 µs (min 2.00) (1 of 2 rounds); ikpy not in this run |" \
        in table_lines[0]
    assert "Peers: pin 4.1.0." in text and "† Quoted" not in text
