"""The evaluator's closed loop in C (khepmj/sim/closed_loop.c), built on first use.

Between two control steps the numpy lockstep loop costs about a third of a physics
step per robot (numpy, and the batch's state copies); written per robot in C and run by
MuJoCo's own thread pool (`mjb_apply`), whole episodes go by with no Python between
steps. The source is compiled against the installed MuJoCo's headers and library with
the system C compiler ($CC, else cc, gcc or clang) and cached under
$XDG_CACHE_HOME/khepmj (default ~/.cache/khepmj), keyed by the source, the compiler,
the flags and MuJoCo's version and path. Where no compiler works, `load()`
returns None and the evaluator keeps its numpy loop (KHEPMJ_NATIVE=0 forces that).
"""

import ctypes
import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np

from khepmj.world import motion, sensors

SOURCE = Path(__file__).with_name("closed_loop.c")
# no -march=native (a cached build runs on any CPU of its kind) and no fused multiply-adds (plain IEEE sums)
FLAGS = ["-O2", "-shared", "-fPIC", "-std=c99", "-D_DEFAULT_SOURCE", "-ffp-contract=off", "-fno-fast-math"]

MAX_IR_EDGES = 16  # as closed_loop.c
_loaded = None  # the library, False once building failed in this process
_warned = False


class Episodes(ctypes.Structure):
    """Mirror of the C struct Episodes (field for field, same order)."""

    _fields_ = [
        ("base_qpos", ctypes.c_int), ("pose_kind", ctypes.c_int), ("pose_nq", ctypes.c_int), ("nu", ctypes.c_int),
        ("action_wheels", (ctypes.c_double * 2) * 4), ("motor_map", (ctypes.c_double * 2) * 3),
        ("substeps", ctypes.c_int), ("nlamp", ctypes.c_int),
        ("range_adr", ctypes.c_int * 8),
        ("sensor_pos_mm", (ctypes.c_double * 2) * 8), ("sensor_angle", ctypes.c_double * 8),
        ("lamps_mm", ctypes.POINTER(ctypes.c_double)), ("goal_mm", ctypes.c_double * 2),
        ("job_lamps_mm", ctypes.POINTER(ctypes.c_double)),
        ("n_ir_edges", ctypes.c_int), ("ir_edges_mm", ctypes.c_double * MAX_IR_EDGES),
        ("ir_counts", ctypes.c_double * (MAX_IR_EDGES + 1)),
        ("ir_range_mm", ctypes.c_double), ("ir_max", ctypes.c_double), ("ir_dark_levels", ctypes.c_double),
        ("light_dark", ctypes.c_double), ("light_min", ctypes.c_double), ("light_range_mm", ctypes.c_double),
        ("light_half_angle", ctypes.c_double), ("light_depth", ctypes.c_double),
        ("sensor_reach_mm", ctypes.c_double), ("wheel_speed", ctypes.c_double),
        ("cast_rays", ctypes.c_int), ("site_id", ctypes.c_int * 8), ("site_body", ctypes.c_int),
        ("cutoff_m", ctypes.c_double * 8), ("ray_reach_mm", ctypes.c_double), ("sensor_offset_mm", ctypes.c_double),
        ("nbox", ctypes.c_int), ("ndisc", ctypes.c_int), ("nplane", ctypes.c_int),
        ("boxes", ctypes.POINTER(ctypes.c_double)), ("discs", ctypes.POINTER(ctypes.c_double)),
        ("planes", ctypes.POINTER(ctypes.c_double)),
        ("max_steps", ctypes.c_int), ("noisy", ctypes.c_int), ("goal_radius_mm", ctypes.c_double),
        ("genomes", ctypes.POINTER(ctypes.c_double)), ("genome", ctypes.POINTER(ctypes.c_int64)),
        ("key", ctypes.POINTER(ctypes.c_uint64)), ("qpos0", ctypes.POINTER(ctypes.c_double)),
        ("nq", ctypes.c_int),
        ("steps", ctypes.POINTER(ctypes.c_int64)), ("final_xy_m", ctypes.POINTER(ctypes.c_double)),
        ("path", ctypes.POINTER(ctypes.c_double)), ("unstable", ctypes.POINTER(ctypes.c_int8)),
    ]


def _mujoco_files():
    root = Path(mujoco.__file__).parent
    libs = sorted(root.glob("libmujoco.so*")) + sorted(root.glob("libmujoco*.dylib"))
    return root / "include", (libs[0] if libs else None)


def _compiler() -> list[str] | None:
    """The C compiler's command line ($CC may hold several words, e.g. 'ccache gcc')."""
    for words in (shlex.split(os.environ.get("CC", "")), ["cc"], ["gcc"], ["clang"]):
        if words and shutil.which(words[0]):
            return [shutil.which(words[0]), *words[1:]]
    return None


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "khepmj"


def _first_error(stderr: str) -> str:
    lines = stderr.strip().splitlines() or ["?"]
    return next((line for line in lines if "error" in line), lines[0]).strip()


def build(rebuild: bool = False) -> Path:
    """The compiled library's path, compiling it if the cache lacks it; raises RuntimeError."""
    include, lib = _mujoco_files()
    cc = _compiler()
    if cc is None:
        raise RuntimeError("no C compiler found (set CC) to build khepmj's native closed loop")
    if lib is None or not (include / "mujoco" / "mjbatch.h").exists():
        raise RuntimeError(f"MuJoCo {mujoco.__version__} has no batch C API (mjbatch.h) to build the native loop on")
    # the library path is in the key: -rpath ties a build to one installation of MuJoCo
    key = hashlib.sha256(SOURCE.read_bytes() + mujoco.__version__.encode() + " ".join(FLAGS + cc).encode()
                         + str(lib.resolve()).encode() + sys.platform.encode()).hexdigest()[:16]
    target = _cache_dir() / f"closed_loop-{key}.so"
    if target.exists() and not rebuild:
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    # compile beside the target, then rename: several processes may build at once
    fd, tmp = tempfile.mkstemp(suffix=".so", dir=target.parent)
    os.close(fd)
    try:
        cmd = [*cc, *FLAGS, "-I", str(include), "-o", tmp, str(SOURCE), str(lib), f"-Wl,-rpath,{lib.parent}", "-lm"]
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        except subprocess.TimeoutExpired:
            raise RuntimeError(f"{Path(cc[0]).name} took over 120 s to build {SOURCE.name}") from None
        if done.returncode != 0:
            raise RuntimeError(f"{Path(cc[0]).name} could not build {SOURCE.name}: {_first_error(done.stderr)}")
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target


def _open(path: Path):
    lib = ctypes.CDLL(str(path))
    lib.khepmj_episodes.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
                                    ctypes.POINTER(Episodes), ctypes.c_int, ctypes.c_char_p, ctypes.c_int]
    lib.khepmj_episodes.restype = ctypes.c_int
    return lib


def load():
    """The closed-loop library, or None (no compiler, or KHEPMJ_NATIVE=0): then numpy's loop runs."""
    global _loaded, _warned
    if os.environ.get("KHEPMJ_NATIVE", "1") == "0":
        return None
    if _loaded is None:
        try:
            try:
                _loaded = _open(build())
            except (OSError, AttributeError):  # a cached build that does not load: build it again, once
                _loaded = _open(build(rebuild=True))
        except (RuntimeError, OSError, AttributeError) as exc:
            _loaded = False
            if not _warned:
                print(f"khepmj: {exc}; the evaluator runs its numpy loop (slower, same numbers)", file=sys.stderr)
                _warned = True
    return _loaded or None


def _ptr(a: np.ndarray, ctype):
    return a.ctypes.data_as(ctypes.POINTER(ctype))


# How the native loop reads the rangefinders. "skip" (the default): MuJoCo's sensors are off (the
# world's evaluator_model) and the loop casts each ray itself only when its site lies within the
# IR range (plus a margin) of an obstacle's footprint: a farther ray reads "nothing" whatever it
# would hit. "all": cast every ray (the same readings; tests/test_simulator.py compares). "mujoco":
# MuJoCo's own rangefinders in mj_step and its profiling timers on the system clock, untouched
# (the numpy loop's way, and the whole native loop's before issue 11).
RAY_MODES = ("mujoco", "skip", "all")
# closed_loop.c's pose_kind: how it reads a pose from qpos, per robot model (World.poses)
POSE_KINDS = ("wheeled", "planar", "upright")
RAY_MARGIN_MM = 1.0  # a ray's reach beyond the IR range, against rounding


def _sensor_offset_mm(world) -> float:
    return float(np.hypot(world.sensor_pos_mm[:, 0], world.sensor_pos_mm[:, 1]).max()) + RAY_MARGIN_MM


def run_episodes(lib, world, genomes: np.ndarray, genome: np.ndarray, keys: np.ndarray, qpos0: np.ndarray,
                 max_steps: int, goal_radius_mm: float, noisy: bool, threads: int, trajectory: bool,
                 rays: str = "skip", job_lamps: np.ndarray | None = None):
    """job_lamps: (n, nlamp, 2) each job's own lamps in mm, the goal first (khepmj.world.sensors.job_lamps),
    or None for the world's. Returns (steps (n,), final x, y in m (n, 2), the robot's pose qpos per step
    (n, max_steps + 1, pose_nq) or None,
    unstable (n,) bool: MuJoCo reset the simulation)."""
    n = len(genome)
    obstacles = world.ray_obstacles() if rays == "skip" else None
    if rays == "skip" and obstacles is None:
        rays = "all"  # some geom is not a fixed upright box, cylinder, sphere or plane
    m = world.model if rays == "mujoco" else world.evaluator_model
    boxes, discs, planes = obstacles if obstacles is not None else (np.zeros((0, 6)), np.zeros((0, 3)),
                                                                    np.zeros((0, 6)))
    arrays = dict(genomes=np.ascontiguousarray(genomes, dtype=np.float64),
                  genome=np.ascontiguousarray(genome, dtype=np.int64),
                  key=np.ascontiguousarray(keys, dtype=np.uint64),
                  qpos0=np.ascontiguousarray(qpos0, dtype=np.float64),
                  lamps=np.ascontiguousarray(world.lamps_mm, dtype=np.float64),
                  job_lamps=None if job_lamps is None else np.ascontiguousarray(job_lamps, dtype=np.float64),
                  boxes=np.ascontiguousarray(boxes, dtype=np.float64),
                  discs=np.ascontiguousarray(discs, dtype=np.float64),
                  planes=np.ascontiguousarray(planes, dtype=np.float64))
    steps = np.zeros(n, dtype=np.int64)
    final = np.zeros((n, 2))
    unstable = np.zeros(n, dtype=np.int8)
    path = np.zeros((n, max_steps + 1, world.pose_nq)) if trajectory else None
    e = Episodes()
    e.base_qpos, e.substeps, e.nlamp = world.base_qpos, motion.SUBSTEPS, len(world.lamps_mm)
    e.pose_kind, e.pose_nq, e.nu = POSE_KINDS.index(world.robot_model), world.pose_nq, m.nu
    for a in range(4):
        e.action_wheels[a][:] = [float(v) for v in motion.ACTION_WHEELS[a]]
    for i in range(m.nu):
        e.motor_map[i][:] = [float(v) for v in world.motor_map[i]]
    e.cast_rays = RAY_MODES.index(rays)
    e.site_id[:] = [int(s) for s in world.sensor_site]
    e.site_body = world.chassis_body
    e.cutoff_m[:] = [float(c) for c in world.rangefinder_cutoff]
    e.ray_reach_mm, e.sensor_offset_mm = sensors.IR_RANGE_MM + RAY_MARGIN_MM, _sensor_offset_mm(world)
    e.nbox, e.ndisc, e.nplane = len(boxes), len(discs), len(planes)
    e.boxes, e.discs = _ptr(arrays["boxes"], ctypes.c_double), _ptr(arrays["discs"], ctypes.c_double)
    e.planes = _ptr(arrays["planes"], ctypes.c_double)
    e.range_adr[:] = [int(a) for a in world.rangefinder_adr]
    for k in range(8):
        e.sensor_pos_mm[k][:] = [float(v) for v in world.sensor_pos_mm[k]]
    e.sensor_angle[:] = [float(v) for v in world.sensor_angle]
    e.lamps_mm = _ptr(arrays["lamps"], ctypes.c_double)
    e.goal_mm[:] = [float(v) for v in world.goal_mm]
    if job_lamps is not None:
        if arrays["job_lamps"].shape != (n, len(world.lamps_mm), 2):
            raise RuntimeError(f"job lamps of shape {arrays['job_lamps'].shape}: "
                               f"expected ({n}, {len(world.lamps_mm)}, 2)")
        e.job_lamps_mm = _ptr(arrays["job_lamps"], ctypes.c_double)
    e.n_ir_edges = len(sensors.IR_EDGES_MM)
    e.ir_edges_mm[:e.n_ir_edges] = sensors.IR_EDGES_MM.tolist()
    e.ir_counts[:e.n_ir_edges + 1] = sensors.IR_COUNTS.tolist()
    e.ir_range_mm, e.ir_max, e.ir_dark_levels = sensors.IR_RANGE_MM, sensors.IR_MAX, sensors.IR_DARK_MAX + 1
    e.light_dark, e.light_min, e.light_range_mm = sensors.LIGHT_DARK, sensors.LIGHT_MIN, sensors.LIGHT_RANGE_MM
    e.light_half_angle, e.light_depth = float(sensors.LIGHT_HALF_ANGLE), sensors.LIGHT_DEPTH
    e.sensor_reach_mm, e.wheel_speed = sensors.SENSOR_REACH_MM, motion.WHEEL_SPEED_RAD_S
    e.max_steps, e.noisy, e.goal_radius_mm = int(max_steps), int(bool(noisy)), float(goal_radius_mm)
    e.genomes = _ptr(arrays["genomes"], ctypes.c_double)
    e.genome = _ptr(arrays["genome"], ctypes.c_int64)
    e.key = _ptr(arrays["key"], ctypes.c_uint64)
    e.qpos0, e.nq = _ptr(arrays["qpos0"], ctypes.c_double), m.nq
    e.steps, e.final_xy_m = _ptr(steps, ctypes.c_int64), _ptr(final, ctypes.c_double)
    e.path = _ptr(path, ctypes.c_double) if trajectory else None
    e.unstable = _ptr(unstable, ctypes.c_int8)
    error = ctypes.create_string_buffer(1000)
    # MuJoCo's profiling timers cost 0.6-0.7 us a step on the system clock: quiet them while the
    # episodes run, unless the user set a clock (mujoco.set_mjcb_time) to time them
    quiet_clock = int(mujoco.get_mjcb_time() is None and rays != "mujoco")
    failed = lib.khepmj_episodes(m._address, n, int(threads), ctypes.byref(e), quiet_clock, error, len(error))
    message = error.value.decode(errors="replace")
    if failed < 0:
        raise RuntimeError(f"the closed loop could not make a batch of {n} simulations: {message}")
    if failed:
        raise RuntimeError(f"the closed loop failed in {failed} simulation(s): {message}")
    return steps, final, path, unstable.astype(bool)
