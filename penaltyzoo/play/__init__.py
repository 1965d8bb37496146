"""Playing: the agent protocol and its registry, a match between a keeper and a kicker, the
trial records, frames for rendering, and the single-agent Gymnasium views."""
