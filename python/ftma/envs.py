"""ftma's maneuvering task as Gymnasium environments.

`ManeuverVectorEnv(num_envs, ...)` is a `gymnasium.vector.VectorEnv` of `num_envs` aircraft
flown together by ftma's executor in one process; `ManeuverEnv(...)` is one of them as a
`gymnasium.Env`, registered as ``ftma/Maneuver-v0``. Both fly the task `ftma train` flies,
configured by the same TOML keys (`config`: a file or a preset's name; `set`: overrides).

The task (seed paper §3, configurable): from a trimmed start (default 8,000 ft, Mach 0.6) to
the targets (default 10,000 ft, Mach 0.65) within the time limit (default 120 s at 10
decisions per second).

* Observation: `Box(-1, 1, (16,), float32)`, the configured `observation.inputs` (the paper's
  16 state variables by default, or the target-error variant) scaled by their ranges.
* Action: `Discrete(k)`, an index into the configured tableau (Table 1's five by default:
  stick ±, throttle ±, no-op), or with ``action="continuous"`` `Box(-1, 1, (2,), float32)`:
  longitudinal stick and throttle rates as fractions of the tableau's steps per decision.
* Reward: −reward_scale × cost (the configured cost) + shaping, plus γ × the terminal value
  on the step that crashes or departs, so the discounted sum of rewards is ftma's task
  return.
* ``terminated``: crash, departure or a non-finite state; ``truncated``: the time limit.
* ``info``: ``h_err_ft`` and ``mach_err`` (errors to the targets), ``cost``, and ``end``
  ("time_limit", "crash", "departure", "diverged") on the step an episode ends; a reset's
  info has ``start`` (the start's index) instead of ``cost``.
* Resets copy a trimmed start state (no re-trim). ``starts="eval"`` also trims the
  evaluation's perturbed starts and draws each episode's start from them uniformly; each
  episode also draws the number its turbulence and sensor noise are keyed on. Both draws come
  from the environment's ``np_random`` (seeded by ``reset(seed=...)``), so an episode repeats
  for the same seed. ``reset(options={"start": k})`` flies from start ``k`` instead (the
  autoresets after it draw again).

The vector environment autoresets in Gymnasium's ``NEXT_STEP`` mode: the step after an
episode ends returns the new episode's first observation with reward 0, and ignores that
environment's action. Its environment ``i`` reset with ``seed=s`` draws as a `ManeuverEnv`
reset with ``seed=s + i``, so it steps exactly as `gymnasium.vector.SyncVectorEnv` of
`ManeuverEnv`s (tested).
"""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Mapping, Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from ._ftma import Maneuver

#: The registered id of `ManeuverEnv`.
ENV_ID = "ftma/Maneuver-v0"
#: Instance numbers (the key of an episode's model random numbers) are drawn below this.
INSTANCE_LIMIT = 1 << 24


def _override(key: str, value: Any) -> str:
    """`key=value` in TOML syntax, as `ftma train --set` takes it."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, (int, float, np.integer, np.floating)):
        text = repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    elif isinstance(value, (str, os.PathLike)):
        text = json.dumps(os.fspath(value))
    elif isinstance(value, (list, tuple)):
        text = json.dumps([v.item() if isinstance(v, np.generic) else v for v in value])
    else:
        raise TypeError(f"set[{key!r}]: {type(value).__name__} is not a TOML value (bool, number, string or list)")
    return f"{key}={text}"


def _overrides(set: Mapping[str, Any] | Iterable[str] | None) -> list[str]:
    """A dict of dotted keys, or `key=value` strings, as `--set` overrides."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [_override(k, v) for k, v in set.items()]
    out = list(set)
    for s in out:
        if not isinstance(s, str) or "=" not in s:
            raise ValueError(f"set: {s!r} is not a 'key=value' string")
    return out


def _task(num_envs: int, config, config_toml, set, starts, action, jsbsim_root) -> Maneuver:
    sets = _overrides(set)
    if jsbsim_root is not None:
        sets.insert(0, _override("aircraft.jsbsim_root", os.fspath(jsbsim_root)))
    return Maneuver(num_envs, config=None if config is None else os.fspath(config), config_toml=config_toml,
                    set=sets, starts=starts, action=action)


def _spaces(task: Maneuver) -> tuple[spaces.Box, spaces.Space]:
    obs = spaces.Box(-1.0, 1.0, (task.obs_dim,), np.float32)
    if task.action == "continuous":
        act: spaces.Space = spaces.Box(-1.0, 1.0, (2,), np.float32)
    else:
        act = spaces.Discrete(len(task.tableau))
    return obs, act


def _draw(rng: np.random.Generator, n_starts: int, start: int | None = None) -> tuple[int, int]:
    """An episode's start and instance number from `rng` (the same draws in both classes);
    `start`, if given, replaces the drawn start (the draws are made all the same)."""
    drawn = int(rng.integers(n_starts)) if n_starts > 1 else 0
    instance = int(rng.integers(INSTANCE_LIMIT))
    if start is not None:
        if not isinstance(start, (int, np.integer)) or not 0 <= start < n_starts:
            raise ValueError(f"options['start']: {start!r} is not a start index in 0..{n_starts - 1}")
        drawn = int(start)
    return drawn, instance


def _start_option(options: dict | None):
    """The start index ``options={"start": k}`` asks a reset for (None: drawn)."""
    return None if options is None else options.get("start")


class ManeuverEnv(gym.Env):
    """One aircraft flying ftma's maneuvering task (see the module's doc).

    Parameters: `config` (a TOML file or preset name, as ``ftma train --config``; default the
    embedded default preset, the X-31A-class), `config_toml` (a configuration's text instead,
    e.g. `Policy.config_toml`), `set` (overrides: a dict of dotted keys or ``key=value``
    strings), `starts` ("nominal" or "eval"), `action` ("discrete" or "continuous"),
    `jsbsim_root` (where JSBSim-named aircraft are found; default ``$JSBSIM_ROOT`` or the
    jsbsim package's).
    """

    metadata = {"render_modes": []}

    def __init__(self, config=None, *, config_toml: str | None = None, set=None, starts: str = "nominal",
                 action: str = "discrete", jsbsim_root=None, render_mode: str | None = None):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        self.task = _task(1, config, config_toml, set, starts, action, jsbsim_root)
        self.observation_space, self.action_space = _spaces(self.task)
        self._n_starts = len(self.task.start_conditions)
        self._none = np.full(1, -1, np.int64)
        self._started = False

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        start, instance = _draw(self.np_random, self._n_starts, _start_option(options))
        self.task.restart(0, start, instance)
        self._started = True
        h, m = self.task.target_errors()
        return self.task.observe()[0], {"h_err_ft": float(h[0]), "mach_err": float(m[0]), "start": start}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        a: np.ndarray
        if self.task.action == "continuous":
            a = np.asarray(action, dtype=np.float32).reshape(1, 2)
        else:
            a = np.asarray(action).reshape(1)
        obs, reward, terminated, truncated, cost, end, h, m = self.task.step(a, self._none, self._none)
        info: dict[str, Any] = {"h_err_ft": float(h[0]), "mach_err": float(m[0]), "cost": float(cost[0])}
        if end[0]:
            info["end"] = self.task.end_names[end[0]]
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), info


class ManeuverVectorEnv(gym.vector.VectorEnv):
    """`num_envs` aircraft flying ftma's maneuvering task together (see the module's doc);
    the other parameters are `ManeuverEnv`'s.

    Gymnasium's vector API: batched `observation_space` and `action_space` beside the
    `single_` ones, ``NEXT_STEP`` autoreset, `info` as arrays with ``_key`` masks.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int, config=None, *, config_toml: str | None = None, set=None,
                 starts: str = "nominal", action: str = "discrete", jsbsim_root=None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, render_mode: str | None = None):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        mode = AutoresetMode(autoreset_mode) if isinstance(autoreset_mode, str) else autoreset_mode
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode {autoreset_mode!r}: NEXT_STEP or SAME_STEP")
        self.autoreset_mode = mode
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        self.task = _task(num_envs, config, config_toml, set, starts, action, jsbsim_root)
        self.num_envs = num_envs
        self.render_mode = None
        self.single_observation_space, self.single_action_space = _spaces(self.task)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._n_starts = len(self.task.start_conditions)
        self._rngs = [seeding.np_random()[0] for _ in range(num_envs)]
        self._autoreset = np.zeros(num_envs, dtype=np.bool_)
        self._started = False

    def _seed(self, seed: int | Sequence[int] | None) -> None:
        if seed is None:
            return
        seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed: {len(seeds)} seeds for {self.num_envs} environments")
        self._rngs = [seeding.np_random(int(s))[0] for s in seeds]

    def reset(self, *, seed: int | Sequence[int] | None = None,
              options: dict | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed if isinstance(seed, (int, np.integer)) or seed is None else None)
        self._seed(seed)
        starts = np.zeros(self.num_envs, np.int64)
        for i, rng in enumerate(self._rngs):
            starts[i], instance = _draw(rng, self._n_starts, _start_option(options))
            self.task.restart(i, int(starts[i]), instance)
        self._autoreset[:] = False
        self._started = True
        h, m = self.task.target_errors()
        every = np.ones(self.num_envs, np.bool_)
        info = {"h_err_ft": h, "_h_err_ft": every, "mach_err": m, "_mach_err": every.copy(),
                "start": starts, "_start": every.copy()}
        return self.task.observe(), info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        n = self.num_envs
        rs = np.full(n, -1, np.int64)
        ri = np.zeros(n, np.int64)
        for i in np.flatnonzero(self._autoreset):
            rs[i], ri[i] = _draw(self._rngs[i], self._n_starts)
        if self.task.action == "continuous":
            a = np.asarray(actions, dtype=np.float32)
        else:
            a = np.asarray(actions)
        obs, reward, terminated, truncated, cost, end, h, m = self.task.step(a, rs, ri)
        reset = self._autoreset.copy()
        acted = ~reset
        info: dict[str, Any] = {"h_err_ft": h, "_h_err_ft": np.ones(n, np.bool_), "mach_err": m,
                                "_mach_err": np.ones(n, np.bool_)}
        if acted.any():
            info["cost"] = np.where(acted, cost, 0.0)
            info["_cost"] = acted
        ended = end != 0
        if ended.any():
            names = self.task.end_names
            info["end"] = np.array([names[e] if e else None for e in end], dtype=object)
            info["_end"] = ended
        if reset.any():
            info["start"] = np.where(reset, rs, 0)
            info["_start"] = reset
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.SAME_STEP and done.any():
            obs, info = self._reset_now(done, obs, info)
        else:
            self._autoreset = done
        return obs, reward, terminated, truncated, info

    def _reset_now(self, done: np.ndarray, obs: np.ndarray,
                   info: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        """SAME_STEP: restarts the environments that ended in this step; their final
        observation and info move to ``final_obs`` and ``final_info`` (as `SyncVectorEnv`
        lays them out), and the reset's info (errors, ``start``) replaces theirs."""
        n = self.num_envs
        final_obs = np.full(n, None, dtype=object)
        final_info: dict[str, Any] = {}
        for key in [k for k in info if not k.startswith("_")]:
            mask = info["_" + key] & done
            if mask.any():
                final_info[key] = np.where(mask, info[key], None if info[key].dtype == object else 0)
                final_info["_" + key] = mask
        starts = np.zeros(n, np.int64)
        for i in np.flatnonzero(done):
            final_obs[i] = obs[i].copy()
            starts[i], instance = _draw(self._rngs[i], self._n_starts)
            self.task.restart(int(i), int(starts[i]), instance)
        obs = self.task.observe()
        h, m = self.task.target_errors()
        info["h_err_ft"], info["mach_err"] = h, m
        kept = ~done
        for key in ("cost", "end"):
            if key in info:
                info["_" + key] = info["_" + key] & kept
                if info["_" + key].any():
                    info[key] = np.where(info["_" + key], info[key], None if info[key].dtype == object else 0)
                else:
                    del info[key], info["_" + key]
        info["start"], info["_start"] = starts, done.copy()
        info["final_obs"], info["_final_obs"] = final_obs, done.copy()
        info["final_info"], info["_final_info"] = final_info, done.copy()
        self._autoreset[:] = False
        return obs, info
