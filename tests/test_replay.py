"""The golden replay of Appendix D (Table D-1), 1982 mode, answers as run.

Tolerances come from the printed digits: nodes to 4 decimals, pressure altitudes and burns
to 0.01, the departure weight to 0.1 lb (issue 3's acceptance). A printed number that is not
reproduced is a strict xfail stating its difference (docs/fidelity.md, "Open residues").
"""

import subprocess
import sys

import numpy as np
import pytest

from fuelplan.replay import compare, replay

from conftest import FIXTURES

PRINTED_BURNS = [109.62, 72.91, 51.76, 40.52, 52.56, 53.77, 55.04, 40.02, 60.01]
# (altitude node, velocity node) along the optimum path, as the independent reconstruction
# found them (table-d1-findings.md) and as the printed TAS and altitudes imply.
PATH = [(1, 1), (6, 4), (9, 4), (10, 5), (10, 5), (10, 5), (10, 5), (10, 5), (7, 10), (1, 1)]
IOP_PATH = [604, 904, 1005, 1005, 1005, 1005, 1005, 710, 101]


def test_distance_nodes_exact(sample_plan, table_d1):
    assert list(sample_plan.distance_nodes) == table_d1["distance_nodes"]


def test_altitude_and_velocity_nodes_to_printed_digits(sample_plan, table_d1):
    np.testing.assert_array_equal(np.round(sample_plan.altitude_nodes, 4), table_d1["altitude_nodes"])
    np.testing.assert_array_equal(sample_plan.velocity_nodes, table_d1["velocity_nodes"])


def test_optimum_path_identical_at_all_10_nodes(sample_plan, table_d1):
    got = list(zip(sample_plan.altitude_index.tolist(), sample_plan.velocity_index.tolist()))
    assert got == PATH
    assert [row["tas"] for row in table_d1["path"]] == sample_plan.tas.tolist()
    assert sample_plan.iop_path.tolist() == IOP_PATH


def test_all_10_pressure_altitudes_to_0_01_ft(sample_plan, table_d1):
    printed = np.array([row["altitude"] for row in table_d1["path"]])
    assert np.all(np.abs(sample_plan.pressure_altitude - printed) <= 0.005 + 1e-9)


def test_arrival_weight(sample_plan, table_d1):
    assert sample_plan.arrival_weight == table_d1["arrival_weight"]


def test_departure_weight_within_0_1_lb(sample_plan, table_d1):
    assert abs(sample_plan.departure_weight - table_d1["departure_weight"]) < 0.1


def test_departure_weight_within_0_0002_lb(sample_plan, table_d1):
    # With the 1982 kinetic-energy constants (F-28) W(1,1,1) comes within 0.0001 lb.
    assert abs(sample_plan.departure_weight - table_d1["departure_weight"]) < 0.0002


@pytest.mark.xfail(strict=True, reason="R-3: W(1,1,1) = 11784.36440 against the printed "
                   "11784.3645: -0.00010 lb, one unit of the last printed digit")
def test_departure_weight_to_printed_digits(sample_plan, table_d1):
    assert round(sample_plan.departure_weight, 4) == table_d1["departure_weight"]


def test_every_burn_within_0_05_lb(sample_plan):
    assert np.all(np.abs(sample_plan.segment_burn - PRINTED_BURNS) < 0.05)


def test_8_of_9_burns_to_printed_digits(sample_plan):
    # README and docs/fidelity.md: eight of nine to the printed 0.01 lb, segment 4 off.
    equal = np.round(sample_plan.segment_burn, 2) == PRINTED_BURNS
    assert equal.sum() == 8 and not equal[3]


# The open residue, stated (core value - printed), docs/fidelity.md R-2.
_OPEN = {3: "R-2: +0.0058 lb (40.5258 vs 40.52), the constant-speed segment 4"}


@pytest.mark.parametrize("k", range(9), ids=[f"segment{k + 1}" for k in range(9)])
def test_segment_burn_to_printed_digits(sample_plan, k, request):
    if k in _OPEN:
        request.applymarker(pytest.mark.xfail(strict=True, reason=_OPEN[k]))
    assert round(float(sample_plan.segment_burn[k]), 2) == PRINTED_BURNS[k]


def test_forward_burns_sum_beyond_the_weight_difference(sample_plan, table_d1):
    # Table D-1's burns sum to 536.21 lb while its W(1,1,1) - 11250 = 534.36 lb (F-18): the
    # forward pass burns at the start weight, the backward pass at the end weight. The core's
    # forward burns exceed its own weight difference by the printed excess, 1.85 lb, to the
    # rounding of nine printed burns (9 x 0.005 lb) and of the printed weight.
    printed = [seg["b"] for seg in table_d1["segments"]]
    assert printed == PRINTED_BURNS
    printed_excess = sum(printed) - (table_d1["departure_weight"] - table_d1["arrival_weight"])
    core_excess = sample_plan.segment_burn.sum() - (sample_plan.departure_weight - sample_plan.arrival_weight)
    assert core_excess == pytest.approx(printed_excess, abs=9 * 0.005 + 0.0001)
    assert core_excess > 1.5


def test_last_segment_is_idle_flow(sample_plan, king_air):
    # Printed 60.01 lb is idle fuel flow WFIDLE for the segment's time (F-14).
    assert sample_plan.segment_burn[-1] == pytest.approx(king_air["WFIDLE"] * sample_plan.segment_time[-1])


def test_burn_evaluations_pruned_below_the_full_count(sample_plan):
    # 100 + 7 x 100 x 100 + 100 moves in all; the constraints are checked before the burn.
    assert 0 < sample_plan.burn_evaluations < 100 + 7 * 100 * 100 + 100


def test_counts_agree_with_the_independent_reconstruction(sample_plan):
    # table-d1-findings.md counted 28,509 burns with the pruning checks first, and the 2% rule
    # firing in 31 states, never on the optimal path.
    assert sample_plan.burn_evaluations == 28509
    assert sample_plan.two_percent_kept == 31


# ---- the printout, line by line ------------------------------------------------------------

# Every line of Table D-1 the replay does not reproduce to the printed digits, exactly: its
# number among the table's non-blank lines, the printed and the replayed token.
KNOWN_LINE_DIFFS = {
    27: ("-22.50", "-22.00"),          # waypoint 2, the as-run temperature (F-20)
    42: ("-62.90", "-62.00"),          # waypoint 4, the as-run temperature (F-20)
    81: ("11784.3645", "11784.3644"),  # DEPARTURE WEIGHT, -0.0001 lb
    99: ("40.52", "40.53"),            # segment 4's burn (R-2)
}


def _golden_session(answers="answers_as_run.txt"):
    """`fuelplan apple2` fed the answer fixture through standard input."""
    with open(FIXTURES / "appendix_d" / answers) as keyboard:
        run = subprocess.run([sys.executable, "-m", "fuelplan", "apple2"], stdin=keyboard,
                             capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return run.stdout


def test_golden_printout_line_by_line():
    printout = _golden_session()
    printed = (FIXTURES / "appendix_d" / "table_d1.txt").read_text()
    cmp = compare(printout, printed)
    assert cmp.lines == 104
    assert not any(d.text_differs for d in cmp.diffs), [d.printed for d in cmp.diffs]
    found = {d.number: tuple((printed, replayed) for printed, replayed, _ in d.numbers) for d in cmp.diffs}
    assert found == {number: (pair,) for number, pair in KNOWN_LINE_DIFFS.items()}
    assert cmp.numbers_matching == cmp.numbers - len(KNOWN_LINE_DIFFS)


def test_replay_with_the_answers_as_printed_reports_the_altitude_differences(table_d1):
    # With the echoed temperatures only nodes 1, 5 and 10 keep their printed pressure altitude.
    result, _, cmp = replay("as-printed")
    printed = np.array([row["altitude"] for row in table_d1["path"]])
    same = np.abs(result.pressure_altitude - printed) <= 0.005 + 1e-9
    assert np.flatnonzero(same).tolist() == [0, 4, 9]
    assert len(cmp.diffs) > len(KNOWN_LINE_DIFFS)


def test_report_mode_runs_and_differs_from_1982(sample_plan):
    result, _, _ = replay(mode="report")
    assert result.flight.mode == "report"
    assert result.departure_weight > result.arrival_weight
    assert np.all(result.segment_burn > 0)
    # The courses of the waypoints change the headwinds, and with them the optimum.
    assert result.departure_weight != pytest.approx(sample_plan.departure_weight, abs=0.5)
