"""Training: configs, curricula, the resumable training run and multi-seed experiments."""
