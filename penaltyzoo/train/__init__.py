"""Training: configs (config), curricula (curriculum) and their phase hooks (hooks), the run
folder shared with leagues (run_folder), the resumable training run (run) and its summary
(summary), and multi-seed experiments (experiment)."""
