"""The command line as a user meets it: each mistake is one line on stderr, exit status 2,
nothing left behind, no traceback; the help reads as plain text."""

import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from railwear import __main__ as cli
from railwear import config, store
from railwear.__main__ import main
from railwear.progress import LOG_STEPS, ProgressBar


def exit_status(argv):
    """The exit status of ``railwear argv``: returned, or argparse's SystemExit."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def one_error_line(capsys, *options):
    """The captured stderr: one line, with railwear's prefix and the options named."""
    out, err = capsys.readouterr()
    assert "Traceback" not in err + out
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("railwear"), lines[0]
    assert "error:" in lines[0]
    for option in options:
        assert option in lines[0], (option, lines[0])
    return lines[0]


@pytest.mark.parametrize(
    ("argv", "options"),
    [
        (["--workers", "-2"], ["--workers", ">= 1"]),
        (["--workers", "two"], ["--workers", "whole number"]),
        (["--flange-back", "5"], ["--flange-back", "1.2 to 1.5 m"]),
        (["--flange-back", "1360"], ["--flange-back", "millimetres", "1.36"]),
        (["--flange-back", "nan"], ["--flange-back"]),
        (["--wear-scale", "-1"], ["--wear-scale"]),
        (["--hardness", "300"], ["--hardness", "Brinell", "2.94e9"]),
        (["--wheel", "nosuch"], ["--wheel", "LMA", "S1002", ".prw", ".csv"]),
        (["--rail", "nosuch"], ["--rail", "60E1"]),
        (["--wheel", "missing/profile.prw"], ["--wheel", "missing/profile.prw"]),
        (["--quick", "--bogus"], ["--bogus"]),
    ],
)
def test_a_bad_option_is_one_line_naming_it_and_leaves_nothing(tmp_path, capsys, argv, options):
    out = tmp_path / "out"
    assert exit_status(["cycle", *argv, "--out", str(out)]) == 2
    one_error_line(capsys, *options)
    assert not out.exists()


def test_a_bad_line_or_record_file_is_one_line_naming_it(tmp_path, capsys):
    line = tmp_path / "line.toml"
    line.write_text("[tangent]\nshare = 0.9\n[[curve]]\nradius = 4000.0\ncant = 120\n")
    assert exit_status(["cycle", "--line", str(line), "--out", str(tmp_path / "o")]) == 2
    one_error_line(capsys, str(line), "curve[1]")
    record = tmp_path / "record.csv"
    record.write_text("distance [m],level [mm],alignment [mm],cross level [mm],gauge [mm]\n")
    record.write_text(record.read_text() + "0,0,0,0,0\n0.5,0,0,0,0\n")
    assert (
        exit_status(["cycle", "--irregularities", str(record), "--out", str(tmp_path / "o")]) == 2
    )
    one_error_line(capsys, "--irregularities", str(record), "spans 0.5 m")
    assert not (tmp_path / "o").exists()


def test_a_profile_file_of_an_unknown_format_names_the_accepted_suffixes(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    Path("myprofile.txt").write_text("0 0\n1 1\n")
    assert exit_status(["cycle", "--wheel", "myprofile.txt"]) == 2
    line = one_error_line(capsys, "--wheel", "myprofile.txt", ".txt", ".prw", ".whl")
    assert "unknown profile" not in line
    assert not Path("railwear-out").exists()


def test_out_naming_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "results.nc"
    f.write_text("mine")
    assert main(["cycle", "--quick", "--out", str(f)]) == 2
    one_error_line(capsys, "--out", str(f))
    assert f.read_text() == "mine"


def test_a_corrupt_checkpoint_names_the_folder_without_numpy_advice(tmp_path, capsys):
    where = tmp_path / store.CHECKPOINT
    where.mkdir()
    (where / "config.json").write_text(json.dumps(config.Cycle.quick().written()))
    (where / "step-00001.npz").write_bytes(b"not a checkpoint")
    assert main(["cycle", "--quick", "--out", str(tmp_path)]) == 2
    line = one_error_line(capsys, "step-00001.npz")
    assert "pickle" not in line and "unsafe" not in line.lower()


def test_a_checkpoint_of_another_cycle_or_version_is_refused(tmp_path, capsys):
    where = tmp_path / store.CHECKPOINT
    where.mkdir()
    (where / "config.json").write_text(json.dumps(config.Cycle.paper().written()))
    assert main(["cycle", "--quick", "--out", str(tmp_path)]) == 2
    one_error_line(capsys, "another configuration", "--out")
    (tmp_path / "checkpoint.npz").write_bytes(b"old")
    assert main(["cycle", "--quick", "--out", str(tmp_path)]) == 2
    one_error_line(capsys, "earlier railwear version", "--out")


def test_help_is_plain_text_with_defaults_and_the_profile_formats(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    top = capsys.readouterr().out
    assert "``" not in top and "cycle" in top and "calibrate" in top
    with pytest.raises(SystemExit):
        main(["cycle", "--help"])
    text = capsys.readouterr().out
    assert "``" not in text
    assert "re-profiling cycle" in text and f"about {cli.CYCLE_MINUTES} minutes" in text
    for word in ("LMA", "60E1", ".prw", ".whl", "1.353", "2.94e9", "railwear-out"):
        assert word in text, word


def test_no_command_says_what_it_runs_and_how_long(monkeypatch, capsys):
    ran = {}
    monkeypatch.setattr(cli, "_cycle", lambda args: ran.setdefault("args", args) and 0)
    assert main([]) == 0
    assert ran["args"].command == "cycle" and not ran["args"].quick
    err = capsys.readouterr().err
    assert "railwear cycle" in err and f"about {cli.CYCLE_MINUTES} minutes" in err


def _interruptible() -> None:
    # A job started in the background of a non-interactive shell (CI, nohup ... &) has
    # SIGINT ignored, which its children inherit; a user's terminal delivers it.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(tmp_path, *argv):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen(
        [sys.executable, "-m", "railwear", "cycle", "--quick", *argv],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        text=True,
        preexec_fn=_interruptible,
    )


def _wait_for(proc, pattern_in_stderr, deadline=120.0):
    """Read stderr until ``pattern_in_stderr`` appears; return what was read."""
    seen = ""
    end = time.monotonic() + deadline
    while pattern_in_stderr not in seen:
        assert proc.poll() is None, seen
        assert time.monotonic() < end, seen
        seen += proc.stderr.readline()
    return seen


def test_ctrl_c_before_the_first_step_is_one_message_and_leaves_nothing(tmp_path):
    proc = _start(tmp_path, "--out", "o")
    seen = _wait_for(proc, "railwear cycle (km)")
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    err = seen + err
    assert proc.returncode == 130
    assert "Traceback" not in err + out
    assert "nothing kept" in err and "resumes" not in err
    assert not (tmp_path / "o").exists()


def test_ctrl_c_after_a_step_says_where_it_resumes(tmp_path):
    proc = _start(tmp_path, "--out", "o")
    seen = _wait_for(proc, "1500/4500")
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130
    assert "Traceback" not in seen + err + out
    assert "resumes" in err and store.CHECKPOINT in err
    assert store.Store(tmp_path / "o").steps() >= 1


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_to_a_log_is_a_few_whole_lines_without_nan():
    log = io.StringIO()
    bar = ProgressBar(210_000, "railwear cycle (km)", stream=log)
    for done in range(0, 210_001, 1500):
        bar.update(done, "max depth 0.1 mm")
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue()
    assert 15 <= len(lines) <= LOG_STEPS + 2
    assert "estimating" in lines[0] and "nan" not in log.getvalue()
    assert lines[-1].startswith("railwear cycle (km) [" + "#" * 30 + "] 210000/210000")
    assert "done" in lines[-1]


def test_progress_on_a_terminal_redraws_one_line():
    tty = _Tty()
    bar = ProgressBar(3, "x", stream=tty)
    for done in range(4):
        bar.update(done)
    text = tty.getvalue()
    assert text.count("\r") == 4 and text.count("\n") == 1 and "nan" not in text
