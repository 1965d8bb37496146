"""The studies behind ``results/``: the thesis reproduction (``thesis``: its plan, limits,
results, report and findings), the side-bias study and the Stable-Baselines3 peer."""
