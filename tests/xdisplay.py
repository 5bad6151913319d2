"""A virtual X display for the tests that open windows (Xvfb; .ci/run installs it), its windows,
screenshots and keys, and a reader of a subprocess's lines that never hangs a test."""

import contextlib
import os
import queue
import select
import shutil
import struct
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

TOOLS = {"Xvfb": "xvfb", "xwd": "x11-apps", "xwininfo": "x11-utils", "xdotool": "xdotool"}


@contextlib.contextmanager
def virtual_display(size: str = "1024x768"):
    """':N' of a fresh Xvfb server (a free number, chosen by Xvfb itself), stopped afterwards."""
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    if missing:  # CI installs them: a missing one is a failure, not a skip
        pytest.fail(f"{', '.join(missing)} not found: apt-get install {' '.join(TOOLS[t] for t in missing)} "
                    "(as .ci/run does)")
    read, write = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", f"{size}x24", "-nolisten", "tcp"],
                              pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    try:
        ready, _, _ = select.select([read], [], [], 30.0)
        number = os.read(read, 64).decode().strip() if ready else ""
        assert number.isdigit(), "Xvfb did not start within 30 s"
        yield f":{number}"
    finally:
        os.close(read)
        if "glfw" in sys.modules:  # a window this process opened holds a connection: X ends the process with it
            sys.modules["glfw"].terminate()
        server.terminate()
        server.wait(timeout=30)


def window_names(display: str) -> str:
    """xwininfo's tree of the display's windows; "" when a window came or went while xwininfo walked the tree
    (it then exits 1 with "Bad Window"), so a caller asks again rather than fails on that race."""
    tree = subprocess.run(["xwininfo", "-root", "-tree", "-display", display], capture_output=True, text=True)
    if tree.returncode != 0 and "Bad Window" not in tree.stderr and "Bad Drawable" not in tree.stderr:
        raise AssertionError(f"xwininfo could not read {display}: {tree.stderr.strip()}")
    return tree.stdout if tree.returncode == 0 else ""


def wait_for_window(display: str, name: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while f'"{name}"' not in window_names(display):
        assert time.monotonic() < deadline, f"no window named {name!r} on {display} within {timeout_s:g} s"
        time.sleep(0.2)


def screenshot(display: str) -> np.ndarray:
    """The whole screen (H, W, 3) uint8, read from xwd's dump (a 32-bit TrueColor ZPixmap on Xvfb)."""
    dump = subprocess.run(["xwd", "-root", "-silent", "-display", display], capture_output=True, check=True).stdout
    header = struct.unpack(">25I", dump[:100])
    header_size, width, height, byte_order, line, ncolours = (header[i] for i in (0, 4, 5, 7, 12, 19))
    assert header[2] == 2 and line >= 4 * width, f"xwd wrote an image this test does not read: {header[:13]}"
    start = header_size + 12 * ncolours
    pixels = np.frombuffer(dump[start:start + line * height], np.uint8).reshape(height, line)[:, :4 * width]
    pixels = pixels.reshape(height, width, 4)
    return pixels[..., [2, 1, 0]] if byte_order == 0 else pixels[..., [1, 2, 3]]  # BGRX or XRGB


def press(display: str, *keys: str) -> None:
    """xdotool key names (Right, Return, ctrl+q): to the window under the pointer, as a user would."""
    subprocess.run(["xdotool", "key", *keys], env=dict(os.environ, DISPLAY=display), check=True)


class Lines:
    """A subprocess's stdout line by line, each waited for at most timeout_s (a reader thread)."""

    def __init__(self, proc: subprocess.Popen):
        self.proc, self.lines = proc, queue.Queue()
        threading.Thread(target=lambda: [self.lines.put(ln) for ln in proc.stdout] + [self.lines.put(None)],
                         daemon=True).start()

    def next(self, timeout_s: float = 60.0) -> str:
        try:
            line = self.lines.get(timeout=timeout_s)
        except queue.Empty:
            self.proc.kill()
            raise AssertionError(f"no line within {timeout_s:g} s") from None
        assert line is not None, f"the process ended (exit status {self.proc.wait()}): {self.proc.stderr.read()}"
        return line.rstrip("\n")

    def rest(self, timeout_s: float = 120.0) -> tuple[list[str], str]:
        """The lines left and stderr, once the process has exited."""
        self.proc.wait(timeout=timeout_s)
        out = []
        while (line := self.lines.get(timeout=10.0)) is not None:
            out.append(line.rstrip("\n"))
        return out, self.proc.stderr.read()
