"""The studies behind ``results/``: the thesis reproduction, the side-bias study and the
Stable-Baselines3 peer (plans, measurements and report prose)."""
