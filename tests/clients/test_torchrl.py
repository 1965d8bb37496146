"""TorchRL's ``PettingZooWrapper`` over the parallel env: its spec check, a rollout across
several trials (masks respected, outcomes only at the ends, each trial's rewards adding up to
the returns its last info reports) and a few collector batches."""

from __future__ import annotations

import pytest

pytest.importorskip("torchrl")

import torch  # noqa: E402
from torchrl.collectors import Collector  # noqa: E402  (0.15 renamed SyncDataCollector)
from torchrl.envs.libs.pettingzoo import PettingZooWrapper  # noqa: E402
from torchrl.envs.utils import check_env_specs  # noqa: E402

import penaltyzoo  # noqa: E402

MODES = {
    "homogeneous": {"homogeneous": True},
    "box": {},
    "aim-kinematic": {"kicker_actions": "aim", "keeper_observation": "kinematic"},
}


@pytest.mark.parametrize("mode", list(MODES))      # about 3 s each: fast enough for CI
def test_rollout_and_collector_keep_the_contract(mode):
    env = PettingZooWrapper(env=penaltyzoo.parallel_env(**MODES[mode]), seed=0)
    assert set(env.group_map) == {"kicker", "keeper"}
    check_env_specs(env)
    td = env.rollout(300, break_when_any_done=False)
    nxt = td["next"]
    ends = nxt["done"].squeeze(-1)
    assert ends.sum() >= 5, "the rollout must cross several trials"
    outcome = nxt["keeper", "info", "outcome"].squeeze(-1)
    assert ((outcome[ends] >= 0) & (outcome[ends] < len(penaltyzoo.OUTCOMES))).all()
    assert (outcome[~ends] == -1).all()
    if "action_mask" in td["kicker"].keys():
        mask, action = td["kicker", "action_mask"], td["kicker", "action"]
        assert mask.gather(-1, action.long().unsqueeze(-1)).all(), "a masked action was drawn"
    rewards = nxt["keeper", "reward"].reshape(-1)
    returns = nxt["keeper", "info", "keeper_return"].reshape(-1)
    start = 0
    for i in torch.nonzero(ends).flatten().tolist():
        assert torch.isclose(rewards[start:i + 1].sum(), returns[i], rtol=1e-4, atol=1e-3)
        start = i + 1
    collector = Collector(env, policy=None, frames_per_batch=100, total_frames=300)
    frames = 0
    for batch in collector:
        frames += batch.numel()
        assert batch["next", "keeper", "reward"].isfinite().all()
    collector.shutdown()
    assert frames == 300
