"""Trains stable-baselines3's PPO on ftma's vector environment: many aircraft flown by ftma
in one process, one policy learning from all of them.

stable-baselines3 has its own vector-environment API, so `FtmaVecEnv` adapts
`ftma.ManeuverVectorEnv` to it (Gymnasium's SAME_STEP autoreset is what SB3 expects: the step
that ends an episode returns the next one's first observation and puts the last one in
``info["terminal_observation"]``; a time limit is flagged ``TimeLimit.truncated`` so PPO
bootstraps it).

Not run in CI. Needs `pip install ./python stable-baselines3` (PyTorch comes with it). Run:

    python examples/python/train_sb3.py --envs 64 --timesteps 2000000 --out sb3-x31a

It trains on the task `--config` names (default: the embedded default preset, the
X-31A-class model from 8,000 ft / Mach 0.6 to 10,000 ft / Mach 0.65 in 120 s), then flies
the trained policy deterministically from the nominal start and from the evaluation's
perturbed starts and prints each flight's end, return, final errors and whether it
captured (inside the capture tolerances at the time limit), beside the hold-trim baseline.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv

import ftma


class FtmaVecEnv(VecEnv):
    """`ftma.ManeuverVectorEnv` (SAME_STEP autoreset) as a stable-baselines3 `VecEnv`."""

    def __init__(self, env: ftma.ManeuverVectorEnv):
        assert env.autoreset_mode == AutoresetMode.SAME_STEP
        self.env = env
        self._actions = None
        # Each environment's undiscounted return and length so far (SB3's episode info).
        self._ret = np.zeros(env.num_envs)
        self._len = np.zeros(env.num_envs, np.int64)
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)

    def reset(self):
        seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
        obs, _ = self.env.reset(seed=seed)
        self._reset_seeds()
        self._ret[:], self._len[:] = 0.0, 0
        return obs

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.env.step(self._actions)
        done = terminated | truncated
        self._ret += reward
        self._len += 1
        infos = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            infos[i]["end"] = info["final_info"]["end"][i]
            infos[i]["episode"] = {"r": float(self._ret[i]), "l": int(self._len[i])}
            self._ret[i], self._len[i] = 0.0, 0
        return obs, reward.astype(np.float32), done, infos

    def close(self):
        pass

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.env, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        raise NotImplementedError("FtmaVecEnv: set_attr")

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise NotImplementedError("FtmaVecEnv: env_method")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]


def fly(env: ftma.ManeuverEnv, pick, start: int) -> dict:
    """One deterministic flight of `env` from start `start` by `pick(obs) -> action`."""
    obs, info = env.reset(seed=0, options={"start": start})
    ret, disc, steps = 0.0, 1.0, 0
    while True:
        obs, r, terminated, truncated, info = env.step(pick(obs))
        ret += disc * r
        disc *= env.task.gamma
        steps += 1
        if terminated or truncated:
            h_tol, m_tol = env.task.capture_tolerances
            captured = truncated and abs(info["h_err_ft"]) < h_tol and abs(info["mach_err"]) < m_tol
            return {"end": info["end"], "steps": steps, "return": ret,
                    "h_err_ft": info["h_err_ft"], "mach_err": info["mach_err"], "captured": captured}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=None, help="a TOML file or preset name (default: the embedded default)")
    ap.add_argument("--envs", type=int, default=64, help="aircraft flown together (default: 64)")
    ap.add_argument("--timesteps", type=int, default=2_000_000, help="decisions to train on (default: 2,000,000)")
    ap.add_argument("--seed", type=int, default=0, help="PPO's and the environments' seed (default: 0)")
    ap.add_argument("--out", default=None, help="where to save the trained model (default: not saved)")
    ap.add_argument("--load", default=None, help="evaluate this saved model instead of training one")
    args = ap.parse_args()
    if args.load:
        evaluate(PPO.load(args.load), args.config, "loaded " + args.load)
        return

    venv = FtmaVecEnv(ftma.ManeuverVectorEnv(args.envs, args.config, starts="eval",
                                             autoreset_mode=AutoresetMode.SAME_STEP))
    venv.seed(args.seed)
    task = venv.env.task
    print(f"task: {task.aircraft}, {task.start_conditions[0][0]:.0f} ft / Mach {task.start_conditions[0][1]:.3f} -> "
          f"{task.targets[0]:.0f} ft / Mach {task.targets[1]:.3f}, {task.steps_per_trial} decisions, "
          f"{len(task.start_conditions)} starts, gamma {task.gamma}")
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=4096, n_epochs=5, gamma=task.gamma, gae_lambda=0.95,
                learning_rate=3e-4, ent_coef=0.01, seed=args.seed, verbose=0)
    t0 = time.perf_counter()
    done_steps = 0
    chunk = max(args.envs * 256, args.timesteps // 20)
    while done_steps < args.timesteps:
        model.learn(total_timesteps=chunk, reset_num_timesteps=False)
        done_steps = model.num_timesteps
        ep = model.ep_info_buffer
        mean_r = np.mean([e["r"] for e in ep]) if ep else float("nan")
        mean_l = np.mean([e["l"] for e in ep]) if ep else float("nan")
        print(f"{done_steps:>10,} decisions  {time.perf_counter() - t0:7.0f} s  "
              f"mean episode reward {mean_r:9.4f}  mean length {mean_l:6.1f}", flush=True)
    if args.out:
        model.save(args.out)
    evaluate(model, args.config, f"trained {model.num_timesteps:,} decisions in {time.perf_counter() - t0:.0f} s")


def evaluate(model, config, what: str) -> None:
    """Flies `model` deterministically from each of the task's evaluation starts, beside the
    hold-trim baseline, and prints each flight."""
    single = ftma.ManeuverEnv(config, starts="eval")
    starts = single.task.start_conditions
    print(f"\n{what}; deterministic flights from each of the {len(starts)} evaluation starts:")
    captured = 0
    for k, (h, m, psi) in enumerate(starts):
        ppo = fly(single, lambda o: int(model.predict(o, deterministic=True)[0]), k)
        hold = fly(single, lambda o: single.task.noop, k)
        captured += ppo["captured"]
        print(f"start {k} ({h:7.1f} ft, M {m:.4f}, {psi:+5.1f} deg): PPO {ppo['end']} after {ppo['steps']}, "
              f"return {ppo['return']:.4f}, dh {ppo['h_err_ft']:+.1f} ft, dM {ppo['mach_err']:+.4f}, "
              f"captured {ppo['captured']}; hold-trim return {hold['return']:.4f}")
    print(f"captured from {captured} of {len(starts)} starts")


if __name__ == "__main__":
    main()
