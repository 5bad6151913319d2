"""Which OpenGL back end MuJoCo renders off-screen with, on a machine without a display.

MuJoCo reads MUJOCO_GL when `mujoco` is first imported (khepmj imports it at once),
so the choice is made before the first GL context instead: each candidate is probed
by creating a small mujoco.Renderer in a subprocess (a broken driver may crash, not
raise), and the winner is set and mujoco's GL-context module reloaded to pick it up.
A MUJOCO_GL the user set is honoured and only checked.
"""

import importlib
import os
import platform
import subprocess
import sys

from khepmj.errors import KhepmjError

CANDIDATES = ("egl", "osmesa")
# Debian 12 packages each back end needs: PyOpenGL loads libOpenGL.so.0 for egl, and
# libgl1-mesa-dri holds the software rasteriser (llvmpipe) a machine without a GPU uses
DEBIAN_PACKAGES = {"egl": "libegl1 libgl1 libopengl0 libgl1-mesa-dri", "osmesa": "libosmesa6"}
_GL_CONTEXT_MODULE = "mujoco.rendering.classic.gl_context"
_PROBE = (
    "import mujoco\n"
    "m = mujoco.MjModel.from_xml_string('<mujoco/>')\n"
    "r = mujoco.Renderer(m, 16, 16)\n"
    "r.update_scene(mujoco.MjData(m))\n"
    "r.render()\n"
    "r.close()\n"
)
_chosen: str | None = None


def probe(backend: str, timeout_s: float = 60.0) -> str | None:
    """None when MuJoCo renders with MUJOCO_GL=backend, else the last line of its error."""
    env = dict(os.environ, MUJOCO_GL=backend, PYGLFW_PREVIEW="1")
    env.pop("PYOPENGL_PLATFORM", None)  # mujoco.egl / mujoco.osmesa set their own
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                              text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return f"no frame within {timeout_s:g} s"
    if done.returncode == 0:
        return None
    lines = [ln.strip() for ln in done.stderr.splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit status {done.returncode}"


def choose() -> str:
    """Pick (once per process) and activate a back end, or say which package is missing."""
    global _chosen
    if _chosen is not None:
        return _chosen
    user = os.environ.get("MUJOCO_GL", "").strip().lower()
    if user:
        candidates = (user,)
    elif platform.system() == "Linux":
        candidates = CANDIDATES
    else:
        candidates = ("",)  # macOS / Windows: MuJoCo's own default (cgl, glfw, wgl) has a display
    failures = []
    for backend in candidates:
        why = probe(backend)
        if why is None:
            _activate(backend)
            _chosen = backend
            return backend
        failures.append(f"MUJOCO_GL={backend or '(unset)'}: {why}")
    hint = "; ".join(f"{pkgs} for {b}" for b, pkgs in DEBIAN_PACKAGES.items())
    raise KhepmjError(
        f"no OpenGL back end renders off-screen ({' | '.join(failures)}); "
        f"on Debian/Ubuntu apt-get install {hint}, or set MUJOCO_GL to one that works"
    )


def _activate(backend: str) -> None:
    os.environ["MUJOCO_GL"] = backend
    module = sys.modules.get(_GL_CONTEXT_MODULE)
    if module is not None and getattr(module, "_MUJOCO_GL", None) != backend:
        # mujoco.Renderer looks GLContext up on this module each time it is built
        importlib.reload(module)
