"""What every command-line test checks of a bad input: exit 2, one line, no traceback."""


def one_line_error(r):
    """The one `error: ...` line of a finished subprocess `r`, asserting the house rule for bad input."""
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
    return lines[0]
