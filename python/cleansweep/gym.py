"""Gymnasium environments over the engine: learn to steer, weigh or choose the paper's behaviors.

>>> import gymnasium
>>> import cleansweep.gym  # registers cleansweep/Vacuum-v0
>>> env = gymnasium.make("cleansweep/Vacuum-v0", world="paper", behavior="vacuum", action="select")
>>> obs, info = env.reset(seed=0)
>>> sorted(obs)
['dirt', 'heading', 'obstacles', 'percepts']

One environment step is one time unit of the engine (``Sim::tick`` in Rust): the policy is one more
controller beside the paper's, and nothing of the simulation is re-implemented here. Three action spaces,
each a research question:

- ``velocity``: a 2-D velocity (units per time unit, clipped to the maximum speed), vacuum on: learn the
  motion itself; the behavior still senses, so its percepts are in the observation.
- ``gains``: one multiplier (0 to 5) per member of the behavior's ``@sum`` assemblages, 1 being the
  behavior as written: learn the cooperative coordination's weights, step by step.
- ``select``: which member the behavior's top-level competitive operator runs (the FSA's state: forage,
  acquire or vacuum for the paper's task): learn the competitive coordination.

Observations: the dirt and obstacle patches around the robot (``patch`` x ``patch`` cells, world-aligned,
row index growing with y), the heading ``(cos, sin)`` and every percept of the behavior (``percept_names``)
as a ``Dict``, or one flat ``Box`` with ``flatten=True``. Reward: cells newly cleaned minus ``time_cost``;
``terminated`` when the room is clean, ``truncated`` after ``max_episode_steps`` (``gymnasium.make``'s time limit,
2000 as registered).

``gymnasium.make_vec("cleansweep/Vacuum-v0", num_envs=N)`` steps all N environments in Rust in one call,
with the GIL released, and resets an ended episode on the next step (``AutoresetMode.NEXT_STEP``).
See docs/learning.md.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError:  # pragma: no cover (the message is tested from an installed wheel)
    raise ImportError("cleansweep.gym needs Gymnasium: pip install 'cleansweep[learn]'") from None

from cleansweep import _core
from cleansweep._core import ConfigError

ENV_ID = "cleansweep/Vacuum-v0"
ACTIONS = ("velocity", "gains", "select")
_SEED_SPAN = 2**62
_SEED_MAX = 2**64 - 1


def _seed(s: Any, what: str = "seed") -> int:
    """A run's seed as given: a whole number in 0..=2**64 - 1, else a ConfigError naming it."""
    if isinstance(s, bool) or not isinstance(s, int | np.integer) or not 0 <= int(s) <= _SEED_MAX:
        raise ConfigError(f"{what} must be a whole number in 0..={_SEED_MAX}, got {s!r}")
    return int(s)


def _numbers(action: Any, count: int, what: str) -> np.ndarray:
    """An action as exactly ``count`` numbers (float32), else a ConfigError that says what came instead: not
    numbers at all (None, text), or too many or too few (nothing is broadcast or cut)."""
    a = np.asarray(action)
    if a.dtype.kind not in "biuf":
        raise ConfigError(f"{what} must be numbers, got {action!r:.80}")
    if a.size != count:
        raise ConfigError(f"{what} has {a.size} number{'' if a.size == 1 else 's'}; {count} {'was' if count == 1 else 'were'} expected")
    with np.errstate(over="ignore"):
        return a.astype(np.float32).reshape(-1)


# the engine's step limit (exclusive): an episode without max_episode_steps runs until the room is clean
_NO_LIMIT = 100_000_000
# gymnasium.make's time limit for cleansweep/Vacuum-v0, and make_vec's
DEFAULT_EPISODE_STEPS = 2000


def _args(world: Any, behavior: Any, agents: int, battery: float | None, comm: dict | None) -> dict:
    from cleansweep.api import run_args

    if behavior is None:
        behavior = "vacuum"
    return run_args(world=world, agents=agents, seed=0, max_steps=1, behavior=behavior, record_trace=False, battery=battery, comm=comm, threads=1)


def _check(action: str, patch: int, time_cost: float, max_episode_steps: int | None, render_mode: str | None = None) -> None:
    """Every argument the environments share, checked with a message that says which is wrong and why."""
    if render_mode is not None and render_mode != "rgb_array":
        raise ConfigError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
    if action not in ACTIONS:
        from cleansweep.registry import suggest_name

        raise ConfigError(f"unknown action {action!r}{suggest_name(str(action), ACTIONS)}: choose one of {', '.join(ACTIONS)}")
    if not isinstance(patch, int) or isinstance(patch, bool) or patch < 1 or patch % 2 == 0 or patch > 63:
        raise ConfigError(f"patch must be an odd number of cells from 1 to 63, got {patch!r}")
    if max_episode_steps is not None and (
        not isinstance(max_episode_steps, int) or isinstance(max_episode_steps, bool) or not 1 <= max_episode_steps < _NO_LIMIT
    ):
        raise ConfigError(f"max_episode_steps must be a whole number from 1 to {_NO_LIMIT - 1}, got {max_episode_steps!r}")
    try:
        ok = float(time_cost) >= 0 and np.isfinite(float(time_cost))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ConfigError(f"time_cost must be a number at least 0, got {time_cost!r}")


def _observation_space(info: dict, flatten: bool, extra: dict[str, Any] | None = None) -> spaces.Space:
    k = info["patch"]
    percepts = len(info["percept_names"])
    parts: dict[str, Any] = {
        "dirt": spaces.Box(0.0, 1.0, (k, k), np.float32),
        "obstacles": spaces.Box(0.0, 1.0, (k, k), np.float32),
        "heading": spaces.Box(-1.0, 1.0, (2,), np.float32),
        # a heading is in (-pi, pi], a goal distance -1 (none) or more, counts 0 or more
        "percepts": spaces.Box(-4.0, 1e6, (percepts,), np.float32),
    }
    parts.update(extra or {})
    if flatten:
        lo = np.concatenate([np.broadcast_to(s.low, s.shape).ravel() for s in parts.values()]).astype(np.float32)
        hi = np.concatenate([np.broadcast_to(s.high, s.shape).ravel() for s in parts.values()]).astype(np.float32)
        return spaces.Box(lo, hi, lo.shape, np.float32)
    return spaces.Dict(parts)


def _action_space(info: dict) -> spaces.Space:
    if info["action"] == "velocity":
        m = info["max_speed"]
        return spaces.Box(-m, m, (2,), np.float32)
    if info["action"] == "gains":
        return spaces.Box(0.0, info["max_gain"], (info["action_width"],), np.float32)
    return spaces.Discrete(info["choices"])


def _split(rows: np.ndarray, info: dict, flatten: bool, messages: int = 0) -> Any:
    """One observation (rows of shape (D,)) or a batch (shape (N, D)) as the observation space has it."""
    if flatten:
        return rows
    k = info["patch"]
    o = info["offsets"]
    lead = rows.shape[:-1]
    out = {
        "dirt": rows[..., o[0] : o[1]].reshape(*lead, k, k),
        "obstacles": rows[..., o[1] : o[2]].reshape(*lead, k, k),
        "heading": rows[..., o[2] : o[3]],
        "percepts": rows[..., o[3] : o[4]],
    }
    if messages:
        out["heard"] = rows[..., o[4] : o[5]].reshape(*lead, messages, 4)
    return out


class VacuumEnv(gym.Env):
    """One robot cleaning one room, steered by a policy (see the module's doc)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        world: str | Path | Any = "paper",
        behavior: Any = "vacuum",
        action: str = "select",
        patch: int = 11,
        time_cost: float = 0.1,
        max_episode_steps: int | None = None,
        flatten: bool = False,
        render_mode: str | None = None,
        render_scale: int = 6,
        battery: float | None = None,
    ):
        # gymnasium.make keeps max_episode_steps for its TimeLimit wrapper (2000 as registered): the environment itself
        # truncates only when constructed with one
        _check(action, patch, time_cost, max_episode_steps, render_mode)
        if max_episode_steps is None:
            max_episode_steps = _NO_LIMIT - 1
        self._core = _core.Env(_args(world, behavior, 1, battery, None), action, patch, float(time_cost), max_episode_steps, False)
        self.spec_info: dict = dict(self._core.info())
        self.percept_names: list[str] = list(self.spec_info["percept_names"])
        self.action_names: list[str] = list(self.spec_info["action_names"])
        self.flatten = flatten
        self.render_mode = render_mode
        self.render_scale = int(render_scale)
        self.observation_space = _observation_space(self.spec_info, flatten)
        self.action_space = _action_space(self.spec_info)
        self._action = self.spec_info["action"]

    def _row(self, action: Any) -> np.ndarray:
        return _numbers(action, 1 if self._action == "select" else self.spec_info["action_width"], "the action")

    def _info(self) -> dict:
        t, clean, cleanable = self._core.progress()
        return {"t": t, "coverage": clean / cleanable if cleanable else 1.0}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        rows = self._core.reset(int(self.np_random.integers(0, _SEED_SPAN)))
        return _split(rows[0], self.spec_info, self.flatten), self._info()

    def step(self, action: Any):
        rows, rewards, terminated, truncated = self._core.step(self._row(action))
        return _split(rows[0], self.spec_info, self.flatten), float(rewards[0]), terminated, truncated, self._info()

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.render(self.render_scale)
        return None


class VacuumVectorEnv(VectorEnv):
    """``num_envs`` robots each cleaning its own room, stepped together in Rust (``gymnasium.make_vec``)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        world: str | Path | Any = "paper",
        behavior: Any = "vacuum",
        action: str = "select",
        patch: int = 11,
        time_cost: float = 0.1,
        max_episode_steps: int = DEFAULT_EPISODE_STEPS,
        flatten: bool = False,
        render_mode: str | None = None,
        render_scale: int = 6,
        threads: int = 0,
        battery: float | None = None,
    ):
        _check(action, patch, time_cost, max_episode_steps, render_mode)
        if not isinstance(num_envs, int) or isinstance(num_envs, bool) or num_envs < 1:
            raise ConfigError(f"num_envs must be a whole number at least 1, got {num_envs!r}")
        self._core = _core.VecEnv(_args(world, behavior, 1, battery, None), action, patch, float(time_cost), max_episode_steps, num_envs, int(threads))
        self.spec_info: dict = dict(self._core.info())
        self.percept_names = list(self.spec_info["percept_names"])
        self.action_names = list(self.spec_info["action_names"])
        self.num_envs = num_envs
        self.flatten = flatten
        self.render_mode = render_mode
        self.render_scale = int(render_scale)
        self.single_observation_space = _observation_space(self.spec_info, flatten)
        self.single_action_space = _action_space(self.spec_info)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._width = 1 if self.spec_info["action"] == "select" else self.spec_info["action_width"]

    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict | None = None):
        if isinstance(seed, int | np.integer):
            first = _seed(seed)
            if first + self.num_envs - 1 > _SEED_MAX:
                raise ConfigError(
                    f"seed {first} gives the {self.num_envs} environments the seeds {first} to {first + self.num_envs - 1}, past the largest, {_SEED_MAX}"
                )
            seeds = [first + i for i in range(self.num_envs)]
        elif seed is not None:
            seeds = [_seed(s, f"the seed of environment {i}") for i, s in enumerate(seed)]
            if len(seeds) != self.num_envs:
                raise ConfigError(f"{len(seeds)} seeds for {self.num_envs} environments")
        super().reset(seed=None if seed is None else seeds[0])
        if seed is None:
            seeds = [int(s) for s in self.np_random.integers(0, _SEED_SPAN, size=self.num_envs)]
        rows = self._core.reset(seeds)
        return _split(rows, self.spec_info, self.flatten), {}

    def step(self, actions: Any):
        a = _numbers(actions, self.num_envs * self._width, f"the actions of {self.num_envs} environments").reshape(self.num_envs, self._width)
        rows, rewards, terminated, truncated = self._core.step(a)
        return _split(rows, self.spec_info, self.flatten), rewards, terminated, truncated, {}

    def render(self):
        if self.render_mode == "rgb_array":
            return tuple(self._core.render(i, self.render_scale) for i in range(self.num_envs))
        return None


def register_envs() -> None:
    """Register ``cleansweep/Vacuum-v0`` (and its vector entry point) with Gymnasium; done on import."""
    if ENV_ID not in gym.registry:
        gym.register(
            id=ENV_ID,
            entry_point="cleansweep.gym:VacuumEnv",
            vector_entry_point="cleansweep.gym:VacuumVectorEnv",
            max_episode_steps=DEFAULT_EPISODE_STEPS,
            disable_env_checker=False,
        )


register_envs()
