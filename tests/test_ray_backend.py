"""The Ray backend gives the local backend's numbers, bit for bit, also when actors die."""

import csv
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

ray = pytest.importorskip("ray")  # only a guard for machines without the `ray` extra

from khepmj.backends.local import LocalBackend, SimulatorSettings  # noqa: E402
from khepmj.backends.ray import RayBackend  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.sim.controller import GENOME_LENGTH  # noqa: E402
from khepmj.sim.simulator import Jobs  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SETTINGS = SimulatorSettings("corner", max_steps=100)


@pytest.fixture(scope="module")
def workload(corner_world):
    rng = np.random.default_rng(7)
    genomes = rng.normal(0, 1, (40, GENOME_LENGTH))
    n = 200
    pts = corner_world.sample_free(rng, n)
    jobs = Jobs.make(np.arange(n) % 40, pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, n),
                     rng.integers(0, 2**62, n))
    return genomes, jobs


@pytest.fixture(scope="module")
def expected(workload, corner_world):
    backend = LocalBackend(SETTINGS, threads=2, world=corner_world)
    out = backend.evaluate(*workload)
    backend.close()
    assert len(set(out.final_distance_mm.tolist())) > 150, "different jobs differ"
    return out


def assert_same(a, b):
    np.testing.assert_array_equal(a.final_distance_mm, b.final_distance_mm)
    np.testing.assert_array_equal(a.steps, b.steps)
    np.testing.assert_array_equal(a.reached, b.reached)
    assert a.max_steps == b.max_steps


class TestOneBackend:
    """One backend of 2 actors for these tests (the kills count its restarts); it closes after the last of
    them, so that later tests find the session's Ray idle."""

    @pytest.fixture(scope="class")
    def backend(self, local_ray):
        local_ray()
        with RayBackend(SETTINGS, chunks_per_actor=3) as b:  # several chunks per actor, for the kill tests
            yield b

    def test_same_outcomes_as_local(self, backend, workload, expected):
        assert backend.num_actors == 2, "2 CPUs / 1 thread per actor"
        chunks = backend.chunks(len(workload[1]))
        assert len(chunks) == 6 and sorted(np.concatenate(chunks).tolist()) == list(range(200))
        assert_same(backend.evaluate(*workload), expected)
        genomes, jobs = workload
        part = backend.evaluate(genomes, jobs.take(slice(5, 9)))  # fewer jobs than chunks
        np.testing.assert_array_equal(part.final_distance_mm, expected.final_distance_mm[5:9])
        assert len(backend.evaluate(genomes, jobs.take(slice(0, 0)))) == 0

    def test_actor_dies_mid_call(self, backend, workload, expected):
        before = backend.restarts
        ray.get(backend.actors[0].exit_on_chunk.remote(2))  # its second chunk of this call kills it
        assert_same(backend.evaluate(*workload), expected)
        assert backend.restarts == before + 1

    def test_actor_killed_between_calls(self, backend, workload, expected):
        before = backend.restarts
        ray.kill(backend.actors[1])
        assert_same(backend.evaluate(*workload), expected)
        assert backend.restarts == before + 1

    def test_actor_killed_from_another_thread(self, backend, workload, expected):
        genomes, jobs = workload
        many = Jobs.concatenate([jobs] * 10)  # about 2 s of work: the kill at 0.5 s lands in the first chunk
        before, victim = backend.restarts, backend.actors[0]
        killer = threading.Timer(0.5, ray.kill, (victim,))
        killer.start()
        out = backend.evaluate(genomes, many)
        killer.join()
        assert backend.restarts == before + 1 and victim not in backend.actors
        for k in range(10):
            part = slice(200 * k, 200 * (k + 1))
            np.testing.assert_array_equal(out.final_distance_mm[part], expected.final_distance_mm)
            np.testing.assert_array_equal(out.steps[part], expected.steps)

    def test_actor_error_is_the_users_one_line(self, backend, workload):
        genomes, jobs = workload
        with pytest.raises(KhepmjError, match="out of range") as info:
            backend.evaluate(genomes[:3], jobs)
        assert "\n" not in str(info.value)


def test_unreachable_address_fails_fast():
    start = time.monotonic()
    with pytest.raises(KhepmjError, match="no Ray cluster reachable at 127.0.0.1:1") as info:
        RayBackend(SETTINGS, address="127.0.0.1:1")
    assert time.monotonic() - start < 10
    assert "\n" not in str(info.value)
    with pytest.raises(KhepmjError, match="HOST:PORT"):
        RayBackend(SETTINGS, address="nowhere")


COEVOLVE = ROOT / "scripts" / "coevolve.py"
TINY = ["--set", "robots.population=12", "--set", "patterns.population=6",
        "--set", "evaluation.max_steps=100"]


def _log_rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        row.pop("wall_seconds")
    return rows


@pytest.mark.parametrize("method, joins", [(6, False), (11, True)])  # 11: method 8's patterns with CMA-ES robots
def test_coevolve_same_log_on_ray(tmp_path, local_ray, method, joins):
    """Method 6 starts a Ray of its own, as on a laptop; method 11 joins a running one at --ray-address, as on a
    cluster (the session's Ray, idle)."""
    logs = {}
    env = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    joining = ["--ray-address", local_ray()] if joins else []
    for name in ("local", "ray"):
        out = tmp_path / name
        cmd = [sys.executable, str(COEVOLVE), "--method", str(method), "--preset", "quick", "--generations", "2",
               "--seed", "3", "--out", str(out), "--backend", name, *(joining if name == "ray" else []), *TINY]
        proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=240)
        assert proc.returncode == 0, proc.stderr[-2000:]
        logs[name] = _log_rows(out / "log.csv")
    assert len(logs["local"]) == 2
    assert logs["ray"] == logs["local"]


def test_coevolve_unreachable_address_exits_2(tmp_path):
    cmd = [sys.executable, str(COEVOLVE), "--method", "6", "--preset", "quick", "--generations", "1",
           "--out", str(tmp_path / "x"), "--backend", "ray", "--ray-address", "127.0.0.1:1", *TINY]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1].startswith("error: no Ray cluster reachable")
