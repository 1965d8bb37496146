"""Playing: the agent protocol and its registry, the trial loop (a steppable Trial with hooks, and
the drivers that play it), a match between a keeper and a kicker, the trial records, frames for
rendering, and the single-agent Gymnasium views."""
