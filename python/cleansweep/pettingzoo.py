"""A PettingZoo parallel environment: a team of robots in one room, each steered by its own policy.

>>> from cleansweep.pettingzoo import parallel_env
>>> env = parallel_env(agents=3, behavior="team_state", messages=True)
>>> obs, infos = env.reset(seed=0)
>>> sorted(obs)
['robot_0', 'robot_1', 'robot_2']

Each agent has the single environment's observation and action spaces (``cleansweep.gym``): the same
patches, heading and percepts, and ``velocity``, ``gains`` or ``select``. With ``messages=True`` the
observation also has ``heard``: one row per teammate, ``(heard, dx, dy, vacuuming)``, what the medium last
delivered from it (the behavior must broadcast, as ``team_state`` does). An agent's reward is the cells it
cleaned this step minus ``time_cost``; every agent terminates when the room is clean and is truncated
after ``max_cycles`` steps. One step is one time unit of the engine, for the whole team at once.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np

try:
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from pettingzoo import ParallelEnv
except ImportError:  # pragma: no cover (the message is tested from an installed wheel)
    raise ImportError("cleansweep.pettingzoo needs Gymnasium and PettingZoo: pip install 'cleansweep[learn]'") from None

from cleansweep import _core
from cleansweep._core import ConfigError
from cleansweep.gym import _SEED_SPAN, _action_space, _args, _check, _numbers, _observation_space, _split


class VacuumParallelEnv(ParallelEnv):
    """A team cleaning one room (see the module's doc)."""

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "name": "cleansweep_vacuum_v0", "is_parallelizable": True, "render_fps": 30}

    def __init__(
        self,
        agents: int = 3,
        world: str | Path | Any = "paper",
        behavior: Any = "vacuum",
        action: str = "select",
        patch: int = 11,
        time_cost: float = 0.1,
        max_cycles: int = 2000,
        messages: bool = False,
        comm: dict | None = None,
        flatten: bool = False,
        render_mode: str | None = None,
        render_scale: int = 6,
        battery: float | None = None,
    ):
        _check(action, patch, time_cost, max_cycles, render_mode)
        if not isinstance(agents, int) or isinstance(agents, bool) or agents < 1:
            raise ConfigError(f"agents must be a whole number at least 1, got {agents!r}")
        if messages and agents < 2:
            raise ConfigError("messages=True needs teammates: agents=2 or more")
        self._core = _core.Env(_args(world, behavior, agents, battery, comm), action, patch, float(time_cost), max_cycles, bool(messages))
        self.spec_info: dict = dict(self._core.info())
        self.percept_names = list(self.spec_info["percept_names"])
        self.action_names = list(self.spec_info["action_names"])
        self.max_cycles = max_cycles
        self.messages = agents - 1 if messages else 0
        self.flatten = flatten
        self.render_mode = render_mode
        self.render_scale = int(render_scale)
        self.possible_agents = [f"robot_{i}" for i in range(agents)]
        self.agents: list[str] = []
        extra = {"heard": spaces.Box(-np.inf, np.inf, (self.messages, 4), np.float32)} if self.messages else None
        self._observation_space = _observation_space(self.spec_info, flatten, extra)
        self._action_spaces = {a: _action_space(self.spec_info) for a in self.possible_agents}
        self._observation_spaces = {a: self._observation_space for a in self.possible_agents}
        self._rng, _ = seeding.np_random(None)
        self._select = self.spec_info["action"] == "select"
        self._width = 1 if self._select else self.spec_info["action_width"]

    @functools.cache  # noqa: B019 (one space object per agent, as PettingZoo asks)
    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_spaces[agent]

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Space:
        return self._action_spaces[agent]

    def _observations(self, rows: np.ndarray) -> dict:
        return {a: _split(rows[i], self.spec_info, self.flatten, self.messages) for i, a in enumerate(self.possible_agents)}

    def _infos(self) -> dict:
        t, clean, cleanable = self._core.progress()
        cov = clean / cleanable if cleanable else 1.0
        return {a: {"t": t, "coverage": cov} for a in self.possible_agents}

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng, _ = seeding.np_random(seed)
        rows = self._core.reset(int(self._rng.integers(0, _SEED_SPAN)))
        self.agents = list(self.possible_agents)
        return self._observations(rows), self._infos()

    def step(self, actions: dict):
        if not self.agents:
            raise ConfigError("the episode is over: call reset() first")
        a = np.zeros((len(self.possible_agents), self._width), dtype=np.float32)
        for i, name in enumerate(self.possible_agents):
            if name not in actions:
                raise ConfigError(f"no action for {name}: every live agent acts each step")
            a[i] = _numbers(actions[name], self._width, f"the action of {name}")
        rows, rewards, terminated, truncated = self._core.step(a)
        obs = self._observations(rows)
        rew = {name: float(rewards[i]) for i, name in enumerate(self.possible_agents)}
        term = dict.fromkeys(self.possible_agents, bool(terminated))
        trunc = dict.fromkeys(self.possible_agents, bool(truncated))
        infos = self._infos()
        if terminated or truncated:
            self.agents = []
        return obs, rew, term, trunc, infos

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.render(self.render_scale)
        return None

    def close(self) -> None:
        pass


def parallel_env(**kwargs: Any) -> VacuumParallelEnv:
    """A team environment: ``parallel_env(agents=3, world="paper", behavior="vacuum", action="select", messages=False)``."""
    return VacuumParallelEnv(**kwargs)
