"""Simulation: the controllers (MLP, decision tree), the job contract, the batched closed-loop
evaluator (numpy lockstep or the native C loop), the paper's 100-start test and the fingerprint.
Knows nothing of genetic algorithms."""

from khepmj.sim.jobs import Jobs, Outcomes
from khepmj.sim.simulator import BatchSimulator, SimulatorSettings

__all__ = ["BatchSimulator", "Jobs", "Outcomes", "SimulatorSettings"]
