"""Exact, data-only checkpoints of an off-policy agent (OffPolicyAgent.state_dict and
load_state_dict): the networks, optimizers, counters, generators, the n-step window and the
replay, refused whole where they do not fit the agent."""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

import torch


def agent_state(agent) -> dict[str, Any]:
    """A deep copy of what shapes ``agent``'s future behaviour."""
    state = {
        "algorithm": agent.name,
        "cfg": dataclasses.asdict(agent.cfg),
        "seed": agent.seed,
        "nets": {n: dict(net.state_dict()) for n, net in agent._modules().items()},
        "optimizers": {n: getattr(agent, n).state_dict() for n in agent._OPTIMIZERS},
        "tensors": {n: getattr(agent, n).detach() for n in agent._TENSORS},
        "steps": agent.steps,
        "updates": agent.updates,
        "obs": None if agent._obs is None else torch.from_numpy(agent._obs),
        "window": agent.window.state_dict() if agent.window else None,
        "rng": agent.rng.bit_generator.state,
        "torch_rng": agent.generator.get_state(),
    }
    state = copy.deepcopy(state)  # tensors are live references otherwise
    state["replay"] = agent.replay.state_dict()  # already a copy
    return state


def load_agent_state(agent, state: dict[str, Any]) -> None:
    """Load ``state`` (from agent_state) into ``agent``, after checking that it fits."""
    if state["algorithm"] != agent.name:
        raise ValueError(
            f"a {state['algorithm']!r} checkpoint cannot load into {type(agent).__name__}"
        )
    nets = agent._modules()
    if set(state["nets"]) != set(nets):
        raise ValueError(
            f"a checkpoint of networks {sorted(state['nets'])} cannot load into "
            f"{type(agent).__name__} with {sorted(nets)} (pixels and state differ, or "
            "agent.policy_average on and off)"
        )
    if (state.get("window") is None) != (agent.window is None):
        raise ValueError(
            "an n-step checkpoint (agent.n_step > 1) cannot load into a one-step agent, "
            "nor the other way round"
        )
    for n, net in nets.items():
        net.load_state_dict(state["nets"][n])
    for n in agent._OPTIMIZERS:
        getattr(agent, n).load_state_dict(state["optimizers"][n])
    with torch.no_grad():
        for n in agent._TENSORS:
            getattr(agent, n).copy_(state["tensors"][n])
    agent.seed = int(state["seed"])
    agent.steps = int(state["steps"])
    agent.updates = int(state["updates"])
    obs = state["obs"]
    agent._obs = None if obs is None else obs.cpu().numpy().copy()
    if agent.window:
        agent.window.load_state_dict(state["window"], agent.obs_shape, agent.action_shape)
    agent.rng.bit_generator.state = state["rng"]  # the replay shares this generator
    agent.generator.set_state(state["torch_rng"].cpu())
    agent.replay.load_state_dict(state["replay"])
