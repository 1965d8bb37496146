"""The built-in players: scripted kickers and keepers, and the learning DQN keeper."""
