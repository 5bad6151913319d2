"""CMA-ES robots (robots.optimizer: cma) through pycma's ask/tell: nothing of CMA-ES is written here.

CMA-ES minimises, so it is told each robot's negated selection score: the paper's fitness, or with
inter-generation fitness the robot's record over the window; a robot never scored stably is told
one more than the worst told value. Its samples come from its own numpy Generator seeded from the
run seed (pycma's `randn` option), never from numpy's global stream, which pycma's `seed` option
would set and anything else in the process could draw from: the samples depend on the run seed and
the told values alone, not on threads, backend or what else runs. Its linear algebra (the covariance's
eigendecomposition) runs on one BLAS thread: OpenBLAS rounds it differently on one thread than on
several, so the machine's core count would otherwise change the run (and on a busy machine one
thread is also 10x faster, docs/MODEL.md).

Inter-generation fitness needs robots that outlive a generation. A CMA-ES sample does not, so with
it on the best `survivors` robots of a generation are injected into the next (pycma's
`inject(force=True)`: evaluated again as they are, up to the rounding of pycma adding back the mean
it subtracted) and keep their record, as the GA's elites do.

Checkpoints stay plain arrays. CMA-ES's state (mean, step size, covariance, evolution paths) is a
function of its seed and of the values told each generation, so those are what is saved; a resumed
run replays ask/tell with them, simulating nothing, and checks that the replay asks the checkpoint's
robots and ends at its mean and step size.
"""

from dataclasses import dataclass

import cma
import numpy as np
from threadpoolctl import threadpool_limits

from khepmj.config import Config
from khepmj.errors import KhepmjError
from khepmj.evolution import ga
from khepmj.evolution.breeding import Bred
from khepmj.sim.controller import GENOME_LENGTH
from khepmj.world.noise import derive_seed

STREAM = 0xC3A  # the run seed's key for CMA-ES's own random stream
SAVED = ("cma_seed", "cma_told", "cma_mean", "cma_sigma", "cma_version")


def one_blas_thread():
    return threadpool_limits(limits=1, user_api="blas")


def told_values(score: np.ndarray) -> np.ndarray:
    """What CMA-ES is told for selection scores (higher better): their negation, finite everywhere."""
    told = -np.asarray(score, dtype=float)
    bad = ~np.isfinite(told)
    if bad.any():
        told[bad] = told[~bad].max() + 1.0 if (~bad).any() else 0.0
    return told


@dataclass
class _Position:
    """Where the live CMA-ES stands: it has asked `robots` (the generation after `told` rows)."""

    es: cma.CMAEvolutionStrategy
    asked: list
    robots: np.ndarray
    generations: int


class CmaRobots:
    def __init__(self, cfg: Config):
        r = cfg.robots
        self.population = r.size()
        self.sigma0 = r.cma.sigma0
        self.diagonal = r.cma.covariance == "diagonal"
        self.survivors = r.cma.survivors if cfg.coevolution.inter_generation else 0
        self.seed = derive_seed(cfg.seed, STREAM)
        self.ga_shape = (r.population, GENOME_LENGTH)
        self.position: _Position | None = None

    def fresh(self) -> cma.CMAEvolutionStrategy:
        """CMA-ES at generation 0: mean 0 (the GA's), step size sigma0, its own seeded stream."""
        stream = np.random.default_rng(self.seed)
        opts = {"popsize": self.population, "CMA_diagonal": self.diagonal, "seed": np.nan,
                "randn": lambda n, dim: stream.standard_normal((n, dim)),
                "verbose": -9, "verb_log": 0, "verb_disp": 0}  # no output files, no printing
        return cma.CMAEvolutionStrategy(np.zeros(GENOME_LENGTH), self.sigma0, opts)

    def first(self, rng: np.random.Generator) -> Bred:
        # drawn and unused: the patterns drawn next from rng are then those of a GA run with this seed
        rng.normal(0.0, 1.0, self.ga_shape)
        with one_blas_thread():
            es = self.fresh()
            asked = es.ask()
        robots = np.array(asked)
        self.position = _Position(es, asked, robots, 0)
        return Bred(robots, np.full(len(robots), -1, dtype=np.int64),
                    self.saved(es, np.zeros((0, self.population))))

    def next(self, robots: np.ndarray, score: np.ndarray, saved: dict, rng: np.random.Generator) -> Bred:
        here = self.at(robots, saved)
        told = told_values(score)
        with one_blas_thread():
            here.es.tell(here.asked, told.tolist())
            asked, origin = self.ask(here.es, robots, told)
        history = np.concatenate([np.asarray(saved["cma_told"], dtype=float), told[None]], axis=0)
        new = np.array(asked)
        self.position = _Position(here.es, asked, new, len(history))
        return Bred(new, origin, self.saved(here.es, history))

    def ask(self, es: cma.CMAEvolutionStrategy, robots: np.ndarray, told: np.ndarray) -> tuple[list, np.ndarray]:
        """The next generation after `told`: the survivors injected, then asked; origin as Bred's."""
        keep = ga.truncation(-told, self.survivors / len(told))[:self.survivors] if self.survivors else []
        if len(keep):
            es.inject(list(robots[keep]), force=True)
        asked = es.ask()
        origin = np.full(len(asked), -1, dtype=np.int64)
        new = np.array(asked)
        for j in keep:
            # the injected robot comes back as mean + (robot - mean), equal up to rounding
            gap = np.abs(new - robots[j]).max(axis=1)
            gap[origin >= 0] = np.inf
            i = int(np.argmin(gap))
            if gap[i] > 1e-9 * (1.0 + np.abs(robots[j]).max() + np.abs(es.mean).max()):
                raise RuntimeError(f"pycma {cma.__version__} did not return an injected robot in ask()")
            origin[i] = j
        return asked, origin

    def saved(self, es: cma.CMAEvolutionStrategy, told: np.ndarray) -> dict:
        return {"cma_seed": np.int64(self.seed), "cma_told": told, "cma_mean": np.array(es.mean, dtype=float),
                "cma_sigma": np.float64(es.sigma), "cma_version": np.array(cma.__version__)}

    def at(self, robots: np.ndarray, saved: dict) -> _Position:
        """The live CMA-ES that asked `robots`, rebuilt by replaying `saved` when this object has none."""
        p = self.position
        told = saved.get("cma_told")
        if p is not None and told is not None and p.generations == len(told) and np.array_equal(p.robots, robots):
            return p
        self.position = self.replay(robots, saved)
        return self.position

    def replay(self, robots: np.ndarray, saved: dict) -> _Position:
        missing = [k for k in SAVED if k not in saved]
        if missing:
            raise KhepmjError(f"the checkpoint has no '{missing[0]}': it was not written by a run of CMA-ES "
                              "(robots.optimizer: cma); resume it with its own config")
        if int(saved["cma_seed"]) != self.seed:
            raise KhepmjError(f"the checkpoint's CMA-ES seed {int(saved['cma_seed'])} is not this run's "
                              f"({self.seed}); resume it with its own config")
        told = np.asarray(saved["cma_told"], dtype=float)
        with one_blas_thread():
            es = self.fresh()
            asked = es.ask()
            previous = np.array(asked)
            for row in told:
                es.tell(asked, row.tolist())
                asked, _ = self.ask(es, previous, row)
                previous = np.array(asked)
        if not (np.array_equal(previous, robots) and np.array_equal(es.mean, saved["cma_mean"])
                and float(es.sigma) == float(saved["cma_sigma"])):
            raise KhepmjError(f"replaying CMA-ES's {len(told)} generations did not rebuild the checkpoint's robots, "
                              f"mean and step size (pycma {cma.__version__} here, {saved['cma_version']} when "
                              "written; or another CPU's rounding): resume it with that pycma, on that machine")
        return _Position(es, asked, previous, len(told))
