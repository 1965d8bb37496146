"""Deep league learners: DQN players that train as best responses on batched games.

The league's DQN keeper learns trial by trial in the one trial loop, about 8,000 trials a
league; these learn on N games at once (``penaltyzoo.envs.batch_game.BatchedPenalty``), which
the league's learning tasks hand their matches to (``learn_against``).  They reuse the DQN
keeper's network, optimiser and TD update (``penaltyzoo.agents.dqn.learner``).

* :mod:`~penaltyzoo.agents.deep_br.settings`: the batched numbers (games, exploration, updates);
* :mod:`~penaltyzoo.agents.deep_br.features`: the observation, and the clock beside it;
* :mod:`~penaltyzoo.agents.deep_br.batch_replay`: a replay that takes N transitions at once;
* :mod:`~penaltyzoo.agents.deep_br.opponents`: frozen league opponents driven on the batch;
* :mod:`~penaltyzoo.agents.deep_br.keeper_games`, :mod:`~penaltyzoo.agents.deep_br.kicker_games`:
  the training and playing loops of each role;
* :mod:`~penaltyzoo.agents.deep_br.base`: acting, checkpoints; and the two players,
  :mod:`~penaltyzoo.agents.deep_br.keeper` (``deep-keeper``) and
  :mod:`~penaltyzoo.agents.deep_br.kicker` (``deep-kicker``).
"""
