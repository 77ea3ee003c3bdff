"""Flies an agent trained by `ftma train` in Python: loads its checkpoint as `ftma.Policy`,
builds the vector environment of the task it was trained on (`Policy.config_toml`), flies
it greedily from the nominal start and the evaluation's perturbed starts, and prints each
flight's end, return and final errors (optionally plots the altitudes with matplotlib).

    ftma train --config smoke --out runs/smoke          # or any run's checkpoint
    pip install ./python
    python examples/python/fly_checkpoint.py runs/smoke/checkpoints/agent000.safetensors [--plot alt.png]
"""

import argparse

import numpy as np

import ftma

ap = argparse.ArgumentParser(description="fly an ftma checkpoint in Python")
ap.add_argument("checkpoint", help="an agentNNN.safetensors written by ftma train (its .json beside it)")
ap.add_argument("--envs", type=int, default=8, help="flights, each from a start drawn from the evaluation's (default: 8)")
ap.add_argument("--plot", default=None, help="write the altitude histories to this PNG (needs matplotlib)")
args = ap.parse_args()

policy = ftma.Policy.load(args.checkpoint)
print(policy)
env = ftma.ManeuverVectorEnv(args.envs, config_toml=policy.config_toml, starts="eval")
obs, info = env.reset(seed=0)
starts = info["start"]
gamma = env.task.gamma
ret, disc = np.zeros(args.envs), np.ones(args.envs)
alive = np.ones(args.envs, bool)
altitude = [env.task.get("position/h-sl-ft")]
results: dict[int, tuple[str, float, float]] = {}
while alive.any():
    obs, reward, terminated, truncated, info = env.step(policy.act(obs))
    ret += np.where(alive, disc * reward, 0.0)
    disc *= gamma
    altitude.append(np.where(alive, env.task.get("position/h-sl-ft"), np.nan))
    for j in np.flatnonzero(alive & (terminated | truncated)):
        results[int(j)] = (str(info["end"][j]), float(info["h_err_ft"][j]), float(info["mach_err"][j]))
        alive[j] = False
for i, (end, dh, dm) in sorted(results.items()):
    print(f"flight {i} from start {starts[i]}: {end:>10}, return {ret[i]:8.4f}, "
          f"dh {dh:8.1f} ft, dM {dm:+.4f}")
if args.plot:
    import matplotlib.pyplot as plt

    t = np.arange(len(altitude)) * env.task.decision_dt
    plt.plot(t, np.array(altitude))
    plt.axhline(env.task.targets[0], color="k", ls="--", lw=0.8)
    plt.xlabel("time (s)")
    plt.ylabel("altitude (ft)")
    plt.title(f"{policy.aircraft}: agent {policy.agent} after {policy.trials} trials")
    plt.savefig(args.plot, dpi=120)
    print(f"wrote {args.plot}")
