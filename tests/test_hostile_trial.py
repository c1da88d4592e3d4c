"""Found by a fresh hostile trial (issue 25) after the budgets landed, each once exit 3; now bad input, exit 2, one
line naming the file. Each has a twin that differs only where the hostile file does and is not refused so."""

from __future__ import annotations

from pathlib import Path

import pytest

from arm_edits import DATA_DIR, run_cli

TRIAL = DATA_DIR / "hostile" / "trial"


def one_line_error(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, (code, err)
    return err


def test_an_irrational_constant_dh_angle_is_bad_input(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    err = one_line_error(capsys, "check", str(TRIAL / "claims_alpha_pi3.toml"))
    assert "claims_alpha_pi3.toml" in err and "cos or sin is not rational" in err
    twin = tmp_path / "alpha_pi2.toml"  # the same context with alpha = pi/2: derived, the claim judged (it is wrong)
    twin.write_text((TRIAL / "claims_alpha_pi3.toml").read_text().replace('"pi/3"', '"pi/2"'))
    code, out, err = run_cli(capsys, "check", str(twin))
    assert code == 1 and "does not hold" in out and not err


@pytest.mark.parametrize("where", ["[parameters]\nl1 = {}\n", "[[waypoints]]\nt = {}\np = [1, 0]\n"])
def test_an_integer_past_pythons_4300_digits_is_bad_input(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                                          where: str) -> None:
    huge, twin = tmp_path / "huge.toml", tmp_path / "twin.toml"
    huge.write_text(where.format("9" * 5000))
    twin.write_text(where.format("9" * 4000))
    command = ["validate", str(huge)] if "parameters" in where else ["drives", "elbow_direct", "--task", str(huge)]
    assert "more than 4300 digits" in one_line_error(capsys, *command)
    command[-1] = str(twin)  # read, then refused for what it says (too big a number, too few waypoints), not its digits
    code, _, err = run_cli(capsys, *command)
    assert code == 2 and "digits" not in err, err


def test_waypoints_closer_than_a_millisecond_are_bad_input(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    err = one_line_error(capsys, "drives", "elbow_direct", "--task", str(TRIAL / "task_dense.toml"), "--no-sim")
    assert "task_dense.toml" in err and "at least 0.001 s between waypoints" in err
    twin = tmp_path / "task.toml"
    twin.write_text((TRIAL / "task_dense.toml").read_text().replace("t = 1e-300", "t = 0.8"))
    code, _, err = run_cli(capsys, "drives", "elbow_direct", "--task", str(twin), "--no-sim")
    assert code == 0, err
