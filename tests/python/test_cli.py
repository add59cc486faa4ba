"""What a user of the `swan` CLI sees on a terminal: the run progress bar (stderr on a pty)."""
from conftest import run_on_a_terminal


def test_the_run_progress_bar_ends_at_100_percent_on_its_own_line(swan_cli, open_loop_yaml, tmp_path):
    p, err = run_on_a_terminal([swan_cli, "run", open_loop_yaml, "--out", str(tmp_path / "o")])
    assert p.returncode == 0, err
    lines = err.split("\n")
    assert lines[-1] == "", repr(err)              # the bar's line is ended
    bar = lines[-2].split("\r")[-1]
    assert bar == "[####################] 100%", repr(err)
    assert "%" not in "".join(lines[:-2])           # one line of bar, redrawn in place
    assert p.stdout.decode().startswith("status: finished\n")


def test_without_a_terminal_there_is_no_bar(run_cli, open_loop_yaml, tmp_path):
    p = run_cli("run", open_loop_yaml, "--out", tmp_path / "o")
    assert p.returncode == 0 and p.stderr == ""
