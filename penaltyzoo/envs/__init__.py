"""The environments over the simulator: the PettingZoo AEC game, and the pieces it is made of
(observation encoders, action sets, reward schemes, scenarios, drawing, role descriptions)."""
