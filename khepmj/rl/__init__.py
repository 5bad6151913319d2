"""The reinforcement-learning baseline (the [rl] extra): PPO on the vector env (ppo) and its report."""
