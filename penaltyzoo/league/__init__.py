"""Leagues: configs, populations (entries) and their state, a generation's tasks (generation,
tasks), where they run (backends), how results apply (results), matchmaking, ratings, the
league's numbers (metrics) and its report."""
