"""Progress on stderr: lines in a log, a bar on a terminal, the header before the bar, one measure named."""

import io
import os
import pty
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from khepmj import progress
from khepmj.sim.protocol import success_rate
from khepmj.sim.simulator import BatchSimulator

ROOT = Path(__file__).resolve().parent.parent


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_stage_in_a_log_is_a_line_when_it_starts_and_when_it_ends(capsys):
    with progress.stage("video a.mp4", 3, "frames") as bar:
        for _ in range(3):
            bar.update()
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "video a.mp4: 3 frames, started"
    assert re.fullmatch(r"video a\.mp4: done, 3 frames in \d+\.\d s", err[1]), err
    assert len(err) == 2


def test_a_long_stage_in_a_log_says_how_far_it_is_now_and_then():
    now = [0.0]
    out = io.StringIO()
    stage = progress.Stage("test", 10, "runs", stream=out, clock=lambda: now[0])
    for _ in range(10):
        now[0] += progress.LOG_EVERY_S / 4
        stage.update()
    stage.close()
    lines = out.getvalue().splitlines()
    # started after the first run, then every LOG_EVERY_S: runs 5 and 9, then done
    assert lines[0] == "test: 10 runs, started" and lines[-1] == "test: done, 10 runs in 75.0 s"
    assert lines[1:-1] == ["test: 5/10 runs, 38 s, about 38 s left", "test: 9/10 runs, 68 s, about 8 s left"]


def test_a_stage_that_fails_says_nothing_of_its_own():
    log, tty = io.StringIO(), Terminal()
    for stream in (log, tty):
        with pytest.raises(ValueError):
            with progress.Stage("video", 5, "frames", stream=stream):
                raise ValueError("no GL")
    assert log.getvalue() == ""
    assert "video" not in tty.getvalue().rsplit("\r", 1)[-1]  # the bar cleared: the error line starts clean


def test_on_a_terminal_a_stage_is_a_bar_with_time_left():
    tty = Terminal()
    with progress.Stage("success test", 4, "runs", stream=tty) as bar:
        for _ in range(4):
            bar.update()
    text = tty.getvalue()
    assert "success test: 100%" in text and "4/4" in text and "runs/s" in text
    assert re.search(r"\[\d\d:\d\d<\d\d:\d\d", text), text  # elapsed<left
    assert "done" not in text


def test_off_is_silent(capsys):
    with progress.stage("video", 2, "frames", enabled=False) as bar:
        bar.update(2)
    assert capsys.readouterr().err == ""


def test_the_success_test_with_progress_gives_the_same_answer(empty_world, capsys):
    genome = np.random.default_rng(3).normal(0, 1, 323)
    sim = BatchSimulator(empty_world, threads=1, max_steps=40)
    quiet = success_rate(genome, empty_world, trials=2, simulator=sim)
    assert capsys.readouterr().err == ""
    assert success_rate(genome, empty_world, trials=2, simulator=sim, progress=True) == quiet
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "success test on empty.xml, 2 trials x 100 starts: 200 runs, started"
    assert err[1].startswith("success test on empty.xml, 2 trials x 100 starts: done, 200 runs in ")


def test_on_a_terminal_the_header_comes_before_the_bar_and_the_last_line_names_its_measure(tmp_path):
    """The run's header line is printed before the bar starts (it used to break it), and the bar and
    the `done:` line show the same column, best_selection, with the same value at the end."""
    main, child = pty.openpty()
    proc = subprocess.Popen([sys.executable, str(ROOT / "scripts" / "coevolve.py"), "--method", "6", "--seed", "3",
                             "--set", "robots.population=8", "--set", "patterns.population=4",
                             "--set", "evaluation.max_steps=60", "--set", "run.grid_png=false",
                             "--generations", "2", "--out", str(tmp_path / "run")],
                            stdin=subprocess.DEVNULL, stdout=child, stderr=child, cwd=ROOT,
                            env=dict(os.environ, COLUMNS="200"))  # a pty that reports no size: $COLUMNS
    os.close(child)
    out = b""
    while True:
        try:
            chunk = os.read(main, 65536)
        except OSError:  # the child closed its end
            break
        if not chunk:
            break
        out += chunk
    os.close(main)
    assert proc.wait(timeout=120) == 0, out.decode(errors="replace")
    text = out.decode(errors="replace")
    header = text.index("method 6 (")
    assert header < text.index("gen/s"), text
    assert "\r" not in text[header:text.index("\n", header)].rstrip("\r"), "nothing drawn into the header line"
    bar = re.findall(r"best_selection (-?\d+\.\d\d)\]", text)
    done = re.search(r"done: best_selection (-?\d+\.\d\d) ", text)
    assert bar and done, text
    assert bar[-1] == done.group(1)
    with open(tmp_path / "run" / "log.csv") as f:
        last = f.read().splitlines()[-1].split(",")
    assert f"{float(last[4]):.2f}" == done.group(1)  # log.csv's best_selection column
