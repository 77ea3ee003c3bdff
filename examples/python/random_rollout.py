"""A random-policy rollout of ftma's vector environment: 256 aircraft (the default preset's
X-31A-class model, 8,000 ft / Mach 0.6 -> 10,000 ft / Mach 0.65) acting uniformly at random
for 2,000 decisions, autoreset by snapshot, and what became of their episodes: how they
ended, their returns, and how close they came to the targets.

    pip install ./python
    python examples/python/random_rollout.py [--envs 256] [--steps 2000] [--config PRESET_OR_TOML]
"""

import argparse
import collections

import numpy as np

import ftma

ap = argparse.ArgumentParser(description="random-policy rollout of ftma.ManeuverVectorEnv")
ap.add_argument("--envs", type=int, default=256, help="aircraft flown together (default: 256)")
ap.add_argument("--steps", type=int, default=2000, help="decisions per aircraft (default: 2,000)")
ap.add_argument("--config", default=None, help="a TOML file or preset name (default: the embedded default)")
args = ap.parse_args()

env = ftma.ManeuverVectorEnv(args.envs, args.config, starts="eval")
task = env.task
print(f"{args.envs} x {task.aircraft}: {task.steps_per_trial} decisions of {task.decision_dt:.2f} s per episode, "
      f"{len(task.start_conditions)} starts, actions {env.single_action_space}")
obs, info = env.reset(seed=0)
env.action_space.seed(0)
returns = np.zeros(args.envs)
ended: collections.Counter[str] = collections.Counter()
finished_returns: list[float] = []
closest_dh: list[float] = []
for _ in range(args.steps):
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    returns += reward
    for i in np.flatnonzero(terminated | truncated):
        ended[info["end"][i]] += 1
        finished_returns.append(returns[i])
        closest_dh.append(abs(info["h_err_ft"][i]))
    returns[terminated | truncated] = 0.0
print(f"episodes ended: {dict(ended)}")
if finished_returns:
    r = np.array(finished_returns)
    print(f"undiscounted return: mean {r.mean():.3f}, min {r.min():.3f}, max {r.max():.3f}")
    print(f"final |altitude error|: median {np.median(closest_dh):,.0f} ft, best {min(closest_dh):,.0f} ft")
