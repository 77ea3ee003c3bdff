"""ftma's maneuvering task as Gymnasium environments.

`ManeuverVectorEnv(num_envs, ...)` is a `gymnasium.vector.VectorEnv` of `num_envs` aircraft
flown together by ftma's executor in one process; `ManeuverEnv(...)` is one of them as a
`gymnasium.Env`, registered as ``ftma/Maneuver-v0``. Both fly the task `ftma train` flies,
configured by the same TOML keys (`config`: a file or a preset's name; `set`: overrides).
Without `config` that is ``ftma train``'s default, the embedded scratch-x31a preset (the
X-31A-class from 8,000 ft / Mach 0.6 to 10,000 ft / Mach 0.65 in 120 s, one decision per
0.5 s, 5× Table 1's steps, shaping and a capture bonus); ``config="default"`` is the seed
paper's settings (10 decisions per second, Table 1's steps, Table 3's cost).

* Observation: `Box(-1, 1, (16,), float32)`, the configured `observation.inputs` (the paper's
  16 state variables, or the target-error variant) scaled by their ranges (a non-finite
  value, of a diverged state, reads 0).
* Action: `Discrete(k)`, an index into the configured tableau (Table 1: stick ±, throttle ±,
  no-op; ``task.noop`` is the no-op's index), or with ``action="continuous"``
  `Box(-1, 1, (2,), float32)`: longitudinal stick and throttle rates as fractions of the
  tableau's steps per decision (clipped).
* Reward: −reward_scale × cost (the configured cost) + shaping (and capture bonus), plus γ ×
  the terminal value on the step that crashes, departs or diverges, so the discounted sum of
  rewards is the Monte-Carlo return ftma's metrics report (``mc_return``).
* ``terminated``: crash, departure or a non-finite state; ``truncated``: the time limit.
* ``info``: ``h_err_ft`` and ``mach_err`` (errors to the targets), ``cost``, and ``end``
  ("time_limit", "crash", "departure", "diverged") on the step an episode ends; a reset's
  info has ``start`` (the start's index) and ``instance`` instead of ``cost``.
* Resets copy a trimmed start state (no re-trim). ``starts="eval"`` also trims the
  evaluation's perturbed starts and draws each episode's start from them uniformly; each
  episode also draws its instance number, the key of its turbulence and sensor noise. Both
  draws come from the environment's ``np_random`` (seeded by ``reset(seed=...)``), so an
  episode repeats for the same seed. ``reset(options={"start": k, "instance": j})`` flies
  from start ``k`` keyed on ``j`` instead (``ftma eval`` flies its flight ``i`` as instance
  ``i``); the autoresets after it draw again.

The vector environment autoresets in Gymnasium's ``NEXT_STEP`` mode (the step after an
episode ends returns the new episode's first observation with reward 0, and ignores that
environment's action), or ``SAME_STEP`` with ``autoreset_mode=``. Its environment ``i``
reset with ``seed=s`` draws as a `ManeuverEnv` reset with ``seed=s + i``, so it steps exactly
as `gymnasium.vector.SyncVectorEnv` of `ManeuverEnv`s (tested), ``options["reset_mask"]``
included. A refused call (bad actions or options) changes nothing, random draws included.

The environments hold native state and cannot be pickled or copied; build them in each
process (``make_vec(..., vectorization_mode="async")`` does). Forked processes start their
own worker threads.
"""

from __future__ import annotations

import copy
import json
import os
from typing import Any, Iterable, Mapping, Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector.utils import batch_space

try:
    from gymnasium.vector import AutoresetMode
except ImportError:  # gymnasium 1.0: NEXT_STEP only, and no enum for it
    import enum

    class AutoresetMode(enum.Enum):  # type: ignore[no-redef]
        """Gymnasium 1.1's autoreset modes, for gymnasium 1.0."""

        NEXT_STEP = "NextStep"
        SAME_STEP = "SameStep"
        DISABLED = "Disabled"

from ._ftma import INSTANCE_LIMIT, Maneuver

#: The registered id of `ManeuverEnv`.
ENV_ID = "ftma/Maneuver-v0"
# INSTANCE_LIMIT (2^24): instance numbers, the key of an episode's model random numbers, are
# below it (the executor holds them in an f32).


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
    out = [set] if isinstance(set, str) else list(set)
    for s in out:
        if not isinstance(s, str) or "=" not in s:
            raise ValueError(f"set: {s!r} is not a 'key=value' string")
    return out


def _task(num_envs: int, config, config_toml, set, starts, action, jsbsim_root) -> Maneuver:
    """The native task of `num_envs` environments under the classes' parameters."""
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


def _options(options: dict | None, n_starts: int) -> tuple[int | None, int | None]:
    """The start and instance number ``options`` asks a reset for (None: drawn), checked."""
    options = options or {}
    start, instance = options.get("start"), options.get("instance")
    if start is not None and not (isinstance(start, (int, np.integer)) and 0 <= start < n_starts):
        raise ValueError(f"options['start']: {start!r} is not a start index in 0..{n_starts - 1}")
    if instance is not None and not (isinstance(instance, (int, np.integer)) and 0 <= instance < INSTANCE_LIMIT):
        raise ValueError(f"options['instance']: {instance!r} is not an instance number in 0..{INSTANCE_LIMIT - 1}")
    return (None if start is None else int(start)), (None if instance is None else int(instance))


def _draw(rng: np.random.Generator, n_starts: int, start: int | None = None,
          instance: int | None = None) -> tuple[int, int]:
    """An episode's start and instance number from `rng` (the same draws in both classes);
    `start` and `instance`, if given, replace the drawn ones (the draws are made all the
    same, so the stream does not depend on them)."""
    drawn_start = int(rng.integers(n_starts)) if n_starts > 1 else 0
    drawn_instance = int(rng.integers(INSTANCE_LIMIT))
    return (drawn_start if start is None else int(start)), (drawn_instance if instance is None else int(instance))


def _action_array(task: Maneuver, actions: Any, n: int) -> np.ndarray:
    """`actions` as the array `task.step` takes: `(n,)` integers or `(n, 2)` floats, or a
    ValueError naming the shape expected."""
    a = np.asarray(actions, dtype=np.float32) if task.action == "continuous" else np.asarray(actions)
    want = (n, 2) if task.action == "continuous" else (n,)
    if a.shape != want and a.size == int(np.prod(want)) and n == 1:
        a = a.reshape(want)
    if a.shape != want:
        raise ValueError(f"actions: shape {a.shape}, expected {want} ({task.action} actions)")
    return a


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
        self._started = self._ended = False

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        start_opt, instance_opt = _options(options, self._n_starts)
        super().reset(seed=seed)
        start, instance = _draw(self.np_random, self._n_starts, start_opt, instance_opt)
        self.task.restart(0, start, instance)
        self._started, self._ended = True, False
        h, m = self.task.target_errors()
        info = {"h_err_ft": float(h[0]), "mach_err": float(m[0]), "start": start, "instance": instance}
        return self.task.observe()[0], info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        if self._ended:
            raise gym.error.ResetNeeded("the episode has ended: call reset() before step()")
        a = _action_array(self.task, action, 1)
        obs, reward, terminated, truncated, cost, end, h, m = self.task.step(a, self._none, self._none)
        info: dict[str, Any] = {"h_err_ft": float(h[0]), "mach_err": float(m[0]), "cost": float(cost[0])}
        if end[0]:
            info["end"] = self.task.end_names[end[0]]
            self._ended = True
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

    def _seeded(self, seed: int | Sequence[int | None] | None, mask: np.ndarray) -> list[np.random.Generator]:
        """The generators after a reset of the environments in `mask` with `seed` (an int:
        seed + i for environment i; a list: one seed or None per environment; None keeps a
        generator), checked before anything changes."""
        if seed is None:
            return list(self._rngs)
        seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed: {len(seeds)} seeds for {self.num_envs} environments")
        return [seeding.np_random(int(s))[0] if s is not None and m else rng
                for rng, s, m in zip(self._rngs, seeds, mask)]

    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        n = self.num_envs
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(n, np.bool_)
        elif not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (n,) and mask.any()):
            raise ValueError(f"options['reset_mask']: expected a boolean array of shape ({n},) with a True value")
        start_opt, instance_opt = _options(options, self._n_starts)
        rngs = self._seeded(seed, mask)
        super().reset(seed=seed if isinstance(seed, (int, np.integer)) or seed is None else None)
        self._rngs = rngs
        starts = np.zeros(n, np.int64)
        instances = np.zeros(n, np.int64)
        for i in np.flatnonzero(mask):
            starts[i], instances[i] = _draw(self._rngs[i], self._n_starts, start_opt, instance_opt)
            self.task.restart(int(i), int(starts[i]), int(instances[i]))
        self._autoreset[mask] = False
        self._started = True
        h, m = self.task.target_errors()
        info = {"h_err_ft": np.where(mask, h, 0.0), "_h_err_ft": mask.copy(), "mach_err": np.where(mask, m, 0.0),
                "_mach_err": mask.copy(), "start": starts, "_start": mask.copy(), "instance": instances,
                "_instance": mask.copy()}
        return self.task.observe(), info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        n = self.num_envs
        reset = self._autoreset.copy()
        a = _action_array(self.task, actions, n).copy()
        a[reset] = 0  # an autoresetting environment's action is ignored, so not checked
        rs = np.full(n, -1, np.int64)
        ri = np.zeros(n, np.int64)
        # The draws are made on copies and kept only if the step is not refused.
        rngs = list(self._rngs)
        for i in np.flatnonzero(reset):
            rngs[i] = copy.deepcopy(rngs[i])
            rs[i], ri[i] = _draw(rngs[i], self._n_starts)
        obs, reward, terminated, truncated, cost, end, h, m = self.task.step(a, rs, ri)
        self._rngs = rngs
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
            info["start"], info["_start"] = np.where(reset, rs, 0), reset
            info["instance"], info["_instance"] = np.where(reset, ri, 0), reset.copy()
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
        lays them out), and the reset's info (errors, ``start``, ``instance``) replaces theirs."""
        n = self.num_envs
        final_obs = np.full(n, None, dtype=object)
        final_info: dict[str, Any] = {}
        for key in [k for k in info if not k.startswith("_")]:
            mask = info["_" + key] & done
            if mask.any():
                final_info[key] = np.where(mask, info[key], None if info[key].dtype == object else 0)
                final_info["_" + key] = mask
        starts = np.zeros(n, np.int64)
        instances = np.zeros(n, np.int64)
        for i in np.flatnonzero(done):
            final_obs[i] = obs[i].copy()
            starts[i], instances[i] = _draw(self._rngs[i], self._n_starts)
            self.task.restart(int(i), int(starts[i]), int(instances[i]))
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
        info["instance"], info["_instance"] = instances, done.copy()
        info["final_obs"], info["_final_obs"] = final_obs, done.copy()
        info["final_info"], info["_final_info"] = final_info, done.copy()
        self._autoreset[:] = False
        return obs, info
