"""Keepers of the continuous dash action set (``keeper_actions = "continuous"``): the oracle
with continuous dashes (the physical limit of that set), a parameterised-action learner (P-DQN)
and a continuous actor-critic (TD3)."""
