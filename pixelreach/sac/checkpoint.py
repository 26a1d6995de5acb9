"""Exact, data-only checkpoints of an off-policy agent (OffPolicyAgent.state_dict and
load_state_dict): the networks, optimizers, counters, generators, the acting frame stack and
the replay (with the steps whose n-step rows still wait), refused where they do not fit."""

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
        "stack": _stack(agent),
        "rng": agent.rng.bit_generator.state,
        "torch_rng": agent.generator.get_state(),
    }
    state = copy.deepcopy(state)  # tensors are live references otherwise
    state["replay"] = agent.replay.state_dict()  # already a copy
    return state


def load_agent_state(agent, state: dict[str, Any]) -> None:
    """Load ``state`` (from agent_state) into ``agent``, after checking that it fits."""
    if "frames" not in state["replay"]:  # first: nothing else of such a bundle matters
        agent.replay.load_state_dict(state["replay"])  # refuses it in one line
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
    n_step = state["cfg"].get("n_step", 1)  # absent before n-step returns
    if n_step != agent.cfg.n_step:  # its rows and waiting steps differ
        raise ValueError(
            f"an n-step checkpoint of agent.n_step={n_step} cannot load into "
            f"an agent of agent.n_step={agent.cfg.n_step}"
        )
    agent.replay.load_state_dict(state["replay"])  # before the rest: it refuses older replays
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
    if agent.pixels:
        stack = state["stack"]
        frames = None if stack is None else stack.cpu().numpy().copy()
        if frames is not None and frames.shape != (agent.cfg.frame_stack, *agent.frame_shape):
            raise ValueError(f"a frame stack of {frames.shape} does not fit this agent")
        agent.pixels.stack.load(frames)
    agent.rng.bit_generator.state = state["rng"]  # the replay shares this generator
    agent.generator.set_state(state["torch_rng"].cpu())


def _stack(agent) -> torch.Tensor | None:
    """The frames of the training stack acted on (None from the state or between episodes)."""
    frames = agent.pixels.stack.frames if agent.pixels else None
    return None if frames is None else torch.from_numpy(frames)
