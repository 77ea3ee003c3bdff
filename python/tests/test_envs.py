"""ftma's maneuvering task as Gymnasium environments: Gymnasium's own checks, the vector
environment against `gymnasium.vector.SyncVectorEnv` of single ones, returns against
``ftma eval`` (flown by a checkpoint loaded as `ftma.Policy`, and by the hold-trim baseline),
and bad input.

The environments fly ftma's own X-31A-class model (embedded in ftma, no JSBSim needed); the
`ftma` binary (for ``ftma train``/``ftma eval``) is conftest.py's.
"""

import json
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env, data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import ftma
from conftest import FTMA_BIN, needs_binary

# Short episodes (3 s, 30 decisions) with a crash floor 1 ft under the start, so random
# actions end episodes both ways within a test (the perturbed starts differ in Mach and heading).
SHORT = {"task.trial_seconds": 3.0, "task.crash_altitude_ft": 7999.0, "eval.spread_altitude_ft": 0.0}


@pytest.mark.parametrize("action", ["discrete", "continuous"])
def test_the_single_environment_passes_gymnasiums_check_env(action):
    env = gym.make(ftma.ENV_ID, config="smoke", action=action, disable_env_checker=True)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.unwrapped.observation_space == gym.spaces.Box(-1, 1, (16,), np.float32)
    if action == "discrete":
        assert env.unwrapped.action_space == gym.spaces.Discrete(5)
    else:
        assert env.unwrapped.action_space == gym.spaces.Box(-1, 1, (2,), np.float32)


@pytest.mark.parametrize("action,starts,mode", [("discrete", "eval", AutoresetMode.NEXT_STEP),
                                               ("continuous", "nominal", AutoresetMode.NEXT_STEP),
                                               ("discrete", "eval", AutoresetMode.SAME_STEP)])
def test_the_vector_environment_steps_as_gymnasiums_sync_vector_env(action, starts, mode):
    n, steps = 3, 100
    ours = ftma.ManeuverVectorEnv(n, "smoke", set=SHORT, starts=starts, action=action, autoreset_mode=mode)
    sync = SyncVectorEnv([lambda: ftma.ManeuverEnv("smoke", set=SHORT, starts=starts, action=action)] * n,
                         autoreset_mode=mode)
    # The vector API: batched and single spaces, autoreset mode.
    assert ours.metadata["autoreset_mode"] == mode
    assert ours.num_envs == n
    assert ours.single_observation_space == sync.single_observation_space
    assert ours.single_action_space == sync.single_action_space
    assert ours.observation_space == sync.observation_space
    assert ours.action_space == sync.action_space
    a, b = ours.reset(seed=11), sync.reset(seed=11)
    assert data_equivalence(a, b, exact=True), (a, b)
    ours.action_space.seed(5)
    ends = {"time_limit": 0, "crash": 0}
    resets_checked = 0
    for k in range(steps):
        if k == 50:
            # A masked reset, with a seed for one of the two environments it resets.
            mask = np.array([True, False, True])
            a = ours.reset(seed=[7, None, None], options={"reset_mask": mask})
            b = sync.reset(seed=[7, None, None], options={"reset_mask": mask.copy()})
            assert data_equivalence(a, b, exact=True), (a, b)
        act = ours.action_space.sample()
        a, b = ours.step(act), sync.step(act)
        assert data_equivalence(a, b, exact=True), f"step {k}:\n{a}\n{b}"
        obs, reward, terminated, truncated, info = a
        assert obs.dtype == np.float32 and obs.shape == (n, 16) and ours.observation_space.contains(obs)
        assert reward.dtype == np.float64 and reward.shape == (n,)
        assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
        ended = info.get("final_info", info)  # SAME_STEP: the ends' info is the final info
        if "end" in ended:
            for e in ended["end"][ended["_end"]]:
                ends[e] += 1
        if k and "start" in info:
            resets_checked += 1
            if mode == AutoresetMode.NEXT_STEP:
                # The step after an end is the new episode's first observation, reward 0.
                assert np.all(reward[info["_start"]] == 0.0) and not (terminated | truncated)[info["_start"]].any()
            else:
                # The step that ends returns the next episode's first observation.
                assert np.array_equal(info["_start"], terminated | truncated) and info["_final_obs"].any()
    assert ends["time_limit"] > 0 and ends["crash"] > 0, ends
    assert resets_checked > 0


def test_a_reset_can_name_its_start():
    env = ftma.ManeuverEnv("smoke", starts="eval")
    assert len(env.task.start_conditions) == 2
    for k in (0, 1, 1, 0):
        obs, info = env.reset(options={"start": k})
        assert info["start"] == k
        assert info["h_err_ft"] == pytest.approx(env.task.start_conditions[k][0] - env.task.targets[0], abs=0.01)
    vec = ftma.ManeuverVectorEnv(3, "smoke", starts="eval")
    assert list(vec.reset(seed=1, options={"start": 1})[1]["start"]) == [1, 1, 1]
    with pytest.raises(ValueError, match="start"):
        env.reset(options={"start": 2})


def test_make_and_make_vec_build_the_registered_environments():
    env = gym.make(ftma.ENV_ID, config="smoke")
    assert isinstance(env.unwrapped, ftma.ManeuverEnv)
    vec = gym.make_vec(ftma.ENV_ID, num_envs=4, vectorization_mode="vector_entry_point", config="smoke")
    assert isinstance(vec.unwrapped, ftma.ManeuverVectorEnv) and vec.num_envs == 4
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (4, 16)


def _discounted(rewards, gamma):
    return sum(r * gamma**t for t, r in enumerate(rewards))


def _fly(env, pick, instance=0):
    """One episode of a single-environment `env` from its nominal start, keyed on `instance`
    (``ftma eval`` flies its flight 0 as instance 0), actions by `pick(obs)`."""
    obs, _ = env.reset(seed=0, options={"start": 0, "instance": instance})
    rewards, costs, info = [], [], {}
    while True:
        obs, r, terminated, truncated, info = env.step(pick(obs))
        rewards.append(r)
        costs.append(info["cost"])
        if terminated or truncated:
            return rewards, costs, info


# The smoke preset as it is (its agent departs: the terminal value is in what agrees), and
# with shaping, a capture bonus and moderate turbulence (all of them in what agrees).
PLAIN: list[str] = []
SHAPED_TURBULENT = ["cost.shaping_weight=0.05", "cost.capture_bonus=0.03",
                    "aircraft.init_props.atmosphere/turbulence/milspec/severity=4"]


@needs_binary
@pytest.mark.parametrize("sets", [PLAIN, SHAPED_TURBULENT], ids=["plain", "shaped-turbulent"])
def test_a_checkpoint_flown_in_python_returns_what_ftma_eval_reports(tmp_path, sets):
    out = tmp_path / "run"
    subprocess.run([FTMA_BIN, "train", "--config", "smoke", "--set", "agents=1", "--set", "trials=2",
                    *[a for k in sets for a in ("--set", k)], "--out", str(out), "--quiet"],
                   check=True, capture_output=True)
    ckpt = out / "checkpoints" / "agent000.safetensors"
    rows = json.loads(subprocess.run([FTMA_BIN, "eval", "--checkpoint", str(ckpt), "--trials", "1"], check=True,
                                     capture_output=True, text=True).stdout)
    policy = ftma.Policy.load(ckpt)
    assert policy.n_actions == 5 and policy.trials == 2 and policy.agent == 0
    env = ftma.ManeuverEnv(config_toml=policy.config_toml)
    gamma = env.task.gamma
    for row in rows:
        if row["kind"] == "eval":
            rewards, costs, info = _fly(env, lambda o: int(policy.act(o)[0]))
        elif row["kind"] == "noop":
            rewards, costs, info = _fly(env, lambda o: env.task.noop)
        else:
            continue
        assert len(rewards) == row["steps"], row["kind"]
        assert info["end"] == row["end"], row["kind"]
        assert sum(costs) == pytest.approx(row["total_cost"], rel=1e-12), row["kind"]
        assert _discounted(rewards, gamma) == pytest.approx(row["mc_return"], rel=1e-12), row["kind"]
        assert abs(info["h_err_ft"]) == pytest.approx(row["final_abs_dh_ft"], rel=1e-12)
    if sets == PLAIN:
        # The agent's flight ends terminally, so the terminal value is part of what agreed.
        assert any(r["kind"] == "eval" and r["end"] != "time_limit" for r in rows)
    else:
        # The air is turbulent: another instance flies other gusts, another return.
        noop = next(r for r in rows if r["kind"] == "noop")
        other, _, _ = _fly(env, lambda o: env.task.noop, instance=1)
        assert _discounted(other, gamma) != pytest.approx(noop["mc_return"], rel=1e-9)
    # Q-values of a batch: one row per observation, the greedy action their argmax.
    obs = np.stack([env.reset(seed=s)[0] for s in range(3)])
    q = policy.q(obs)
    assert q.shape == (3, 5) and q.dtype == np.float32
    assert np.array_equal(policy.act(obs), q.argmax(axis=1))


def test_a_bad_checkpoint_is_refused_naming_the_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="agent000.safetensors: no such file"):
        ftma.Policy.load(tmp_path / "agent000.safetensors")
    bad = tmp_path / "agent000.safetensors"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(FileNotFoundError, match="agent000.json: the sidecar"):
        ftma.Policy.load(bad)
    bad.write_bytes(b"not a checkpoint")
    (tmp_path / "agent000.json").write_text("{}")
    with pytest.raises(ValueError, match="agent000"):
        ftma.Policy.load(bad)


def test_bad_input_raises_and_leaves_the_environments_usable():
    env = ftma.ManeuverVectorEnv(2, "smoke")
    twin = ftma.ManeuverVectorEnv(2, "smoke")
    env.reset(seed=3), twin.reset(seed=3)
    with pytest.raises(ValueError, match=r"shape \(3,\), expected \(2,\)"):
        env.step(np.array([0, 1, 2]))
    none = np.full(2, -1, np.int64)
    with pytest.raises(ValueError, match="3 values for 2 environments"):
        env.task.step(np.array([0, 1, 2]), none, none)
    with pytest.raises(ValueError, match="action 9 of environment 1"):
        env.step(np.array([0, 9]))
    with pytest.raises(ValueError, match="action -1 of environment 0"):
        env.step(np.array([-1, 0]))
    with pytest.raises(TypeError, match="integer array"):
        env.step(np.array([0.5, 1.0]))
    # Nothing changed: the next step equals the twin's.
    assert data_equivalence(env.step(np.array([0, 2])), twin.step(np.array([0, 2])), exact=True)
    # With an autoreset pending, a refused step draws nothing (the next starts are the
    # twin's), and the resetting environment's action is ignored, not checked.
    short, short_twin = (ftma.ManeuverVectorEnv(2, "smoke", set=SHORT, starts="eval") for _ in range(2))
    for e in (short, short_twin):
        e.reset(seed=5)
        for _ in range(30):
            e.step(np.array([4, 4]))
    assert short._autoreset.all()
    for _ in range(3):
        with pytest.raises(ValueError):
            short.step(np.array([[0, 0]]))
    a = short.step(np.array([-1, 99]))
    assert data_equivalence(a, short_twin.step(np.array([4, 4])), exact=True)
    assert "start" in a[4]
    cont = ftma.ManeuverVectorEnv(2, "smoke", action="continuous")
    cont.reset(seed=0)
    with pytest.raises(ValueError, match="not finite"):
        cont.step(np.array([[0.1, np.nan], [0.0, 0.0]], np.float32))
    with pytest.raises(ValueError, match=r"shape \(2, 3\), expected \(2, 2\)"):
        cont.step(np.zeros((2, 3), np.float32))
    with pytest.raises(ValueError, match="unknown key"):
        ftma.ManeuverVectorEnv(1, "smoke", set={"task.no_such_key": 1})
    with pytest.raises(ValueError, match="task.trial_seconds"):
        ftma.ManeuverVectorEnv(1, "smoke", set={"task.trial_seconds": -1.0})
    with pytest.raises(FileNotFoundError, match="no-such-config.toml"):
        ftma.ManeuverVectorEnv(1, "no-such-config.toml")
    with pytest.raises(FileNotFoundError, match="no-such-aircraft"):
        ftma.ManeuverVectorEnv(1, "smoke", set={"aircraft.name": "no-such-aircraft"})
    with pytest.raises(ValueError, match="starts"):
        ftma.ManeuverVectorEnv(1, "smoke", starts="everywhere")
    with pytest.raises(ValueError, match="reset_mask"):
        env.reset(options={"reset_mask": np.array([1, 0])})
    with pytest.raises(ValueError, match="options\\['instance'\\]"):
        env.reset(options={"instance": -1})
    with pytest.raises(gym.error.ResetNeeded):
        ftma.ManeuverEnv("smoke").step(0)
    # An ended episode needs a reset.
    single = ftma.ManeuverEnv("smoke", set=SHORT)
    single.reset(seed=0)
    while not any(single.step(single.task.noop)[2:4]):
        pass
    with pytest.raises(gym.error.ResetNeeded, match="ended"):
        single.step(single.task.noop)


def test_async_vector_env_of_forked_processes_runs():
    # Gymnasium's AsyncVectorEnv forks its workers (Linux's default start) after building an
    # environment in the parent; each child must start its own worker threads, not wait on
    # the parent's (which a fork does not copy). In a subprocess, so a hang is a timeout.
    script = (
        "import gymnasium as gym, numpy as np, ftma\n"
        "ftma.ManeuverVectorEnv(4, 'smoke').reset(seed=0)\n"  # the parent's threads start
        "envs = gym.make_vec(ftma.ENV_ID, num_envs=2, vectorization_mode='async', config='smoke',\n"
        "                    vector_kwargs={'context': 'fork'})\n"
        "obs, _ = envs.reset(seed=0)\n"
        "for _ in range(5):\n"
        "    obs, r, te, tr, info = envs.step(np.array([0, 2]))\n"
        "envs.close()\n"
        "print(obs.shape)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().endswith("(2, 16)")
