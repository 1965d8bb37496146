"""Leagues: populations, snapshots, matchmaking, worker tasks, backends, ratings and the league's
report."""
