"""The simulator: presets (the numbers), the pymunk simulation of one penalty in rcssserver's
per-cycle order, HFO's referee rules, and the named state it hands out.  Nothing here knows
about agents or learning."""
