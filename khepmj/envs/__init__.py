"""Environments over the evaluator's own stepping: dm_env (dm), Gymnasium (gym: khepmj/Khepera-v0)
and a lockstep vector env (vector)."""
