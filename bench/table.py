"""The benchmark table from the samples of an interleaved run: parsing a case process's
output (the bench protocol, bench/README.md), statistics over rounds, and the Markdown
table of bench/rows.py's rows. Pure functions of their inputs (tests/test_bench_table.py)."""
from __future__ import annotations

import statistics
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence, Union


# --- one case process's output -------------------------------------------------------

@dataclass
class CaseOutput:
    """What one case process printed: its ROW figures, MISSING reasons, VERSION pairs and
    INFO lines (any other line is ignored)."""
    rows: dict[str, float] = field(default_factory=dict)
    missing: dict[str, str] = field(default_factory=dict)
    versions: dict[str, str] = field(default_factory=dict)
    info: list[str] = field(default_factory=list)


def parse_output(text: str) -> CaseOutput:
    out = CaseOutput()
    for line in text.splitlines():
        words = line.split()
        if len(words) >= 3 and words[0] == "ROW":
            try:
                out.rows[words[1]] = float(words[2])
            except ValueError:
                raise ValueError(f"bench protocol: a ROW line whose time is not a number: {line!r}") from None
        elif len(words) >= 2 and words[0] == "MISSING":
            out.missing[words[1]] = " ".join(words[2:]) or "not installed"
        elif len(words) >= 3 and words[0] == "VERSION":
            out.versions[words[1]] = words[2]
        elif len(words) >= 1 and words[0] == "INFO":
            out.info.append(" ".join(words[1:]))
    return out


def parse_listing(text: str) -> dict[str, str]:
    """`--list` output: {case id: description}."""
    cases = {}
    for line in text.splitlines():
        if line.strip():
            case, _, description = line.strip().partition(" ")
            cases[case] = description.strip()
    return cases


# --- statistics over rounds ----------------------------------------------------------

@dataclass(frozen=True)
class Summary:
    """A case over the rounds: min and median of its per-round figures (None when no
    round measured it), how many rounds did, and why the others did not."""
    minimum: float | None
    median: float | None
    measured: int
    rounds: int
    problem: str | None = None  # "missing: ..." or "failed: ..."


def summarise(samples: Sequence[float], rounds: int, problem: str | None = None) -> Summary:
    if not samples:
        return Summary(None, None, 0, rounds, problem or "not measured")
    return Summary(min(samples), statistics.median(samples), len(samples), rounds, problem)


# --- formatting ----------------------------------------------------------------------

def format_seconds(seconds: float) -> str:
    """Three significant figures in µs, ms or s."""
    for scale, unit in ((1e-3, "µs"), (1.0, "ms")):
        if seconds < scale * 0.9995:
            return f"{_three_figures(seconds * 1e3 / scale)} {unit}"
    return f"{_three_figures(seconds)} s"


def _three_figures(value: float) -> str:
    if value >= 100:
        return f"{value:.0f}"
    if value >= 10:
        return f"{value:.1f}"
    return f"{value:.2f}"


def format_ratio(ratio: float) -> str:
    """A peer ÷ pi2kcca ratio; bold below 1 (pi2kcca is the slower)."""
    text = _three_figures(ratio) if ratio >= 1 else f"{ratio:.2f}"
    return f"**{text}**" if ratio < 1 else text


def format_summary(summary: Summary) -> str:
    if summary.median is None:
        return summary.problem or "not measured"
    unit_text = format_seconds(summary.median)
    minimum = format_seconds(summary.minimum)
    same_unit = minimum.split()[-1] == unit_text.split()[-1]
    text = f"{unit_text} (min {minimum.split()[0] if same_unit else minimum})"
    if summary.measured < summary.rounds:
        text += f" ({summary.measured} of {summary.rounds} rounds)"
    return text


# --- the table's rows ----------------------------------------------------------------

@dataclass(frozen=True)
class Peer:
    """A peer measured in this run, by its case id."""
    label: str
    case: str


@dataclass(frozen=True)
class Quoted:
    """A peer's figure measured elsewhere (named in the table's notes), not in this run."""
    label: str
    seconds: float


Medians = Mapping[str, float]
NOT_RUN = "not in this run"  # no program lists the case, or --only left it out


@dataclass(frozen=True)
class Target:
    """A target of the row: its text and a check of this run's medians (None: a case it
    needs was not measured)."""
    text: str
    check: Callable[[str, Medians], Union[bool, None]]


def _limit_text(seconds: float) -> str:
    """A target's limit as written: 25 µs, not 25.0 µs."""
    number, unit = format_seconds(seconds).split()
    return f"{float(number):g} {unit}"


def at_most(seconds: float) -> Target:
    return Target(f"≤ {_limit_text(seconds)}",
                  lambda ours, m: None if ours not in m else m[ours] <= seconds)


def within(factor: float, case: str, name: str) -> Target:
    """pi2kcca's median at most `factor` × the median of another case."""
    return Target(f"no slower than {name}" if factor == 1 else f"≤ {factor:g} × {name}",
                  lambda ours, m: None if ours not in m or case not in m else m[ours] <= factor * m[case])


def faster_than(factor: float, case: str, name: str) -> Target:
    """The peer case's median at least `factor` × pi2kcca's."""
    return Target(f"no slower than {name}" if factor == 1 else f"≥ {factor:g} × faster than {name}",
                  lambda ours, m: None if ours not in m or case not in m else m[case] >= factor * m[ours])


@dataclass(frozen=True)
class Row:
    work: str
    ours: str  # pi2kcca's case id
    peers: tuple[Union[Peer, Quoted], ...] = ()
    targets: tuple[Target, ...] = ()


def row_cells(row: Row, summaries: Mapping[str, Summary]) -> list[str]:
    """The row's cells: work, pi2kcca, peers, ratios (peer ÷ pi2kcca of medians), targets."""
    ours = summaries.get(row.ours, summarise([], 0, NOT_RUN))
    peer_cells, ratio_cells = [], []
    for peer in row.peers:
        if isinstance(peer, Quoted):
            peer_cells.append(f"{peer.label} {format_seconds(peer.seconds)}†")
            theirs = peer.seconds
        else:
            summary = summaries.get(peer.case, summarise([], 0, NOT_RUN))
            peer_cells.append(f"{peer.label} {format_summary(summary)}")
            theirs = summary.median
        if theirs is None or ours.median is None:
            ratio_cells.append("—")
        else:
            ratio_cells.append(format_ratio(theirs / ours.median) + ("†" if isinstance(peer, Quoted) else ""))
    medians = {case: s.median for case, s in summaries.items() if s.median is not None}
    target_cells = []
    for target in row.targets:
        verdict = target.check(row.ours, medians)
        target_cells.append(f"{target.text}: " + {True: "met", False: "**missed**", None: "—"}[verdict])
    return [row.work, format_summary(ours), "; ".join(peer_cells) or "—", "; ".join(ratio_cells) or "—",
            "; ".join(target_cells) or "—"]


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    def line(cells):
        return "| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |"

    return "\n".join([line(header), "|" + "---|" * len(header), *(line(r) for r in rows)])


TABLE_HEADER = ("work", "pi2kcca, median (min)", "peer, median (min)", "ratio peer ÷ pi2kcca (medians)", "target")


def main_table(rows: Sequence[Row], summaries: Mapping[str, Summary]) -> str:
    return markdown_table(TABLE_HEADER, [row_cells(row, summaries) for row in rows])


def cases_of(row: Row) -> set[str]:
    return {row.ours} | {p.case for p in row.peers if isinstance(p, Peer)}


def other_cases_table(rows: Sequence[Row], summaries: Mapping[str, Summary], descriptions: Mapping[str, str]) -> str:
    """The cases no row of the main table shows, so that a new case is seen at once."""
    shown = set().union(*(cases_of(row) for row in rows))
    others = [[case, descriptions.get(case, ""), format_summary(summaries[case])]
              for case in sorted(summaries) if case not in shown]
    return markdown_table(("case", "what", "median (min)"), others) if others else ""
