"""Learn the competitive coordination: choose forage, acquire or vacuum each step (the `select` action).

The paper's FSA decides by hand-written transitions. Here a linear policy over the robot's percepts picks the
state instead, trained by the cross-entropy method (CEM) in numpy on generated rooms, and compared on rooms it
never saw with the random policy and with the paper's FSA. Each candidate policy is scored on several rooms at
once through the vector environment (all episodes stepped in Rust in one call).

    python examples/learn_select.py            # about a minute on two cores
    python examples/learn_select.py --quick    # a smoke run

Needs the `learn` extra (gymnasium, pettingzoo). The result is in docs/learning.md.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import cleansweep
from cleansweep.gym import VacuumVectorEnv


def features(obs: dict) -> np.ndarray:
    """Per environment: bias, obstacle near, dirt detected, distance to it, over dirt, dirt around, dirt ahead."""
    p = obs["percepts"]  # fo (count), dd (distance, -1 none), heading, od (flag)
    dirt = obs["dirt"]
    k = dirt.shape[-1] // 2
    near = dirt[:, k - 1:k + 2, k - 1:k + 2].mean(axis=(1, 2))
    return np.stack([np.ones(len(p)), (p[:, 0] > 0), (p[:, 1] >= 0), np.clip(p[:, 1], 0, 40) / 40, p[:, 3], dirt.mean(axis=(1, 2)), near],
                    axis=1).astype(np.float32)


FEATURES = 7
CHOICES = 3


def score(weights: np.ndarray, rooms: list[int], steps: int) -> np.ndarray:
    """Each candidate's mean return over `rooms` (weights: candidates x CHOICES x FEATURES)."""
    n = len(weights) * len(rooms)
    env = VacuumVectorEnv(num_envs=n, action="select", max_episode_steps=steps, time_cost=0.0)
    obs, _ = env.reset(seed=[r for _ in weights for r in rooms])
    w = np.repeat(weights, len(rooms), axis=0)
    total = np.zeros(n)
    for _ in range(steps):
        act = np.einsum("ncf,nf->nc", w, features(obs)).argmax(axis=1)
        obs, r, *_ = env.step(act)
        total += r
    return total.reshape(len(weights), len(rooms)).mean(axis=1)


def random_return(rooms: list[int], steps: int, seed: int = 0) -> float:
    env = VacuumVectorEnv(num_envs=len(rooms), action="select", max_episode_steps=steps, time_cost=0.0)
    env.reset(seed=rooms)
    env.action_space.seed(seed)
    total = np.zeros(len(rooms))
    for _ in range(steps):
        _, r, *_ = env.step(env.action_space.sample())
        total += r
    return float(total.mean())


def fsa_return(rooms: list[int], steps: int) -> float:
    """The paper's FSA: cells it cleans in the same number of steps, in the same rooms."""
    out = []
    for s in rooms:
        r = cleansweep.run(seed=s, max_steps=steps, behavior="vacuum", record_trace=False)
        out.append(r.summary["coverage"] * r.summary["cleanable_cells"])
    return float(np.mean(out))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few iterations on short episodes")
    ap.add_argument("--iterations", type=int, default=15)
    ap.add_argument("--steps", type=int, default=1500, help="steps per episode")
    args = ap.parse_args()
    iterations, steps, pop, elite = (args.iterations, args.steps, 16, 4) if not args.quick else (2, 200, 8, 2)
    train = [0, 1, 2, 3]
    held_out = list(range(1000, 1010))
    rng = np.random.default_rng(0)
    mean = np.zeros((CHOICES, FEATURES))
    std = np.ones((CHOICES, FEATURES))
    t0 = time.time()
    for it in range(iterations):
        cand = mean + std * rng.standard_normal((pop, CHOICES, FEATURES))
        s = score(cand, train, steps)
        best = cand[np.argsort(s)[-elite:]]
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.05
        print(f"iteration {it + 1:2d}: best {s.max():7.1f}  mean {s.mean():7.1f}  cells per episode on the training rooms")
    learned = float(score(mean[None], held_out, steps)[0])
    rnd = random_return(held_out, steps)
    fsa = fsa_return(held_out, steps)
    print(f"\nheld-out rooms {held_out[0]}-{held_out[-1]}, {steps} steps each, cells cleaned (mean):")
    print(f"  random select   {rnd:7.1f}")
    print(f"  learned (CEM)   {learned:7.1f}")
    print(f"  the paper's FSA {fsa:7.1f}")
    print(f"({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
