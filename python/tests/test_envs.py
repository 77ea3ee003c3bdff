"""ftma's maneuvering task as Gymnasium environments: Gymnasium's own checks, the vector
environment against `gymnasium.vector.SyncVectorEnv` of single ones, returns against
``ftma eval`` (flown by a checkpoint loaded as `ftma.Policy`, and by the hold-trim baseline),
and bad input.

The environments fly ftma's own X-31A-class model (embedded in ftma, no JSBSim needed); the
`ftma` binary (for ``ftma train``/``ftma eval``) is conftest.py's.
"""

import json
import subprocess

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


def _fly(env, pick):
    """One episode of a single-environment `env` (reset with seed 0), actions by `pick(obs)`."""
    obs, _ = env.reset(seed=0)
    rewards, costs, info = [], [], {}
    while True:
        obs, r, terminated, truncated, info = env.step(pick(obs))
        rewards.append(r)
        costs.append(info["cost"])
        if terminated or truncated:
            return rewards, costs, info


@needs_binary
def test_a_checkpoint_flown_in_python_returns_what_ftma_eval_reports(tmp_path):
    out = tmp_path / "run"
    subprocess.run([FTMA_BIN, "train", "--config", "smoke", "--set", "agents=1", "--set", "trials=2",
                    "--out", str(out), "--quiet"], check=True, capture_output=True)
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
            rewards, costs, info = _fly(env, lambda o: 4)
        else:
            continue
        assert len(rewards) == row["steps"], row["kind"]
        assert info["end"] == row["end"], row["kind"]
        assert sum(costs) == pytest.approx(row["total_cost"], rel=1e-12), row["kind"]
        assert _discounted(rewards, gamma) == pytest.approx(row["mc_return"], rel=1e-12), row["kind"]
        assert abs(info["h_err_ft"]) == pytest.approx(row["final_abs_dh_ft"], rel=1e-12)
    # The trained agent's flight here ends terminally (departure or crash), so the terminal
    # value is part of what agreed.
    assert any(r["kind"] == "eval" and r["end"] != "time_limit" for r in rows)
    # Q-values of a batch: one row per observation, the greedy action their argmax.
    obs = np.stack([env.reset(seed=s)[0] for s in range(3)])
    q = policy.q(obs)
    assert q.shape == (3, 5) and q.dtype == np.float32
    assert np.array_equal(policy.act(obs), q.argmax(axis=1))


def test_a_bad_checkpoint_is_refused_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        ftma.Policy.load(tmp_path / "agent000.safetensors")
    bad = tmp_path / "agent000.safetensors"
    bad.write_bytes(b"not a checkpoint")
    (tmp_path / "agent000.json").write_text("{}")
    with pytest.raises(ValueError, match="agent000"):
        ftma.Policy.load(bad)


def test_bad_input_raises_and_leaves_the_environments_usable():
    env = ftma.ManeuverVectorEnv(2, "smoke")
    twin = ftma.ManeuverVectorEnv(2, "smoke")
    env.reset(seed=3), twin.reset(seed=3)
    with pytest.raises(ValueError, match="3 values for 2 environments"):
        env.step(np.array([0, 1, 2]))
    with pytest.raises(ValueError, match="action 9 of environment 1"):
        env.step(np.array([0, 9]))
    with pytest.raises(ValueError, match="action -1 of environment 0"):
        env.step(np.array([-1, 0]))
    with pytest.raises(TypeError, match="integer array"):
        env.step(np.array([0.5, 1.0]))
    # Nothing changed: the next step equals the twin's.
    assert data_equivalence(env.step(np.array([0, 2])), twin.step(np.array([0, 2])), exact=True)
    cont = ftma.ManeuverVectorEnv(2, "smoke", action="continuous")
    cont.reset(seed=0)
    with pytest.raises(ValueError, match="not finite"):
        cont.step(np.array([[0.1, np.nan], [0.0, 0.0]], np.float32))
    with pytest.raises(ValueError, match=r"shape \[2, 3\]"):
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
    with pytest.raises(gym.error.ResetNeeded):
        ftma.ManeuverEnv("smoke").step(0)
