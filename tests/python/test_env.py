"""octosim.env (README "The environment"): Gymnasium's API contract checked as its environment
checker checks it, seeding, VectorEnv against single environments bit for bit, the GIL, bad options."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import octosim
from octosim import spaces
from octosim.env import OBSERVATION_NAMES, OctorotorEnv, VectorEnv
from test_threads import _check

HOVER = 1.6 * 9.81 / 8  # [N] per rotor, the nominal plant's hover thrust

# Everything a seed decides: noisy sensors and the EKF, a drawn mass and a drawn start.
RICH = {"scenario": "hover", "initial_state": {"z": 1.5}, "sensors": {"model": "imu_gnss"},
        "estimator": {"type": "ekf"}}
RICH_OPTIONS = dict(observation="estimated", termination={"max_episode_steps": 6},
                    randomize={"/plant/mass": {"dist": "uniform", "min": 1.4, "max": 1.8},
                               "/initial_state/x": {"dist": "normal", "mean": 0, "sd": 0.2}})


def _check_space(space, n=None):
    assert isinstance(space.shape, tuple)
    assert space.dtype == np.float64
    assert space.low.shape == space.shape and space.high.shape == space.shape
    space.seed(5)
    a = [space.sample() for _ in range(3)]
    space.seed(5)
    b = [space.sample() for _ in range(3)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b)), "sample() is not reproducible after seed()"
    assert all(space.contains(x) for x in a)


@pytest.mark.parametrize("action", ["thrusts", "attitude", "position"])
def test_reset_and_step_return_what_the_checker_checks(action):
    env = OctorotorEnv(action=action)
    _check_space(env.action_space)
    _check_space(env.observation_space)
    assert env.action_space.shape == ((8,) if action == "thrusts" else (4,))
    assert env.observation_space.shape == (16,) and len(OBSERVATION_NAMES) == 16
    assert "render_modes" in env.metadata and env.render_mode is None and env.unwrapped is env
    obs, info = env.reset(seed=11)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float64 and obs.shape == (16,)
    assert obs in env.observation_space
    assert isinstance(info, dict)
    env.action_space.seed(1)
    for _ in range(5):
        out = env.step(env.action_space.sample())
        assert isinstance(out, tuple) and len(out) == 5
        obs, reward, terminated, truncated, info = out
        assert isinstance(obs, np.ndarray) and obs.dtype == np.float64 and obs.shape == (16,)
        assert env.observation_space.contains(obs)
        assert isinstance(reward, float) and np.isfinite(reward)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert isinstance(info, dict)
        if terminated or truncated:
            env.reset()
    env.close()


def test_seeding_is_deterministic_and_seeds_differ():
    env = OctorotorEnv(RICH, **RICH_OPTIONS)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        rows = [obs]
        for k in range(5):
            rows.append(env.step(np.full(8, HOVER * (1 + 0.01 * k)))[0])
        return np.array(rows)

    a, b, c = episode(7), episode(7), episode(8)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    # reset(seed) seeds np_random; a reset without a seed leaves it be and moves to the next episode.
    env.reset(seed=7)
    rng = env.np_random
    first = env.reset()[0]
    assert env.np_random is rng
    assert not np.array_equal(first, a[0])
    # The constructor's seed is the first reset's.
    assert np.array_equal(OctorotorEnv(RICH, seed=7, **RICH_OPTIONS).reset()[0], a[0])


def test_estimated_observations_are_the_navigations_not_the_truth():
    truth = OctorotorEnv(RICH)
    est = OctorotorEnv(RICH, observation="estimated")
    truth.reset(seed=2)
    est.reset(seed=2)
    for _ in range(50):
        o_true = truth.step(np.full(8, HOVER))[0]
        o_est = est.step(np.full(8, HOVER))[0]
    assert np.array_equal(o_true[:12], est.state[:12])  # the same flight: thrusts do not see the sensors
    assert not np.array_equal(o_est, o_true)
    assert np.all(np.abs(o_est - o_true)[[0, 2, 4]] < 0.5)  # the EKF's position is near the truth


def test_step_after_the_end_needs_a_reset():
    env = OctorotorEnv(termination={"max_episode_steps": 2})
    env.reset(seed=1)
    env.step(np.full(8, HOVER))
    *_, truncated, info = env.step(np.full(8, HOVER))
    assert truncated and info["reason"] == "truncated"
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.full(8, HOVER))


def test_render_modes():
    assert OctorotorEnv().render() is None
    env = OctorotorEnv(render_mode="ansi")
    env.reset(seed=1)
    env.step(np.full(8, HOVER))
    text = env.render()
    assert isinstance(text, str) and "z=+1.500" in text
    with pytest.raises(ValueError, match="render_mode"):
        OctorotorEnv(render_mode="human")


@pytest.mark.parametrize("action", ["thrusts", "attitude", "position"])
def test_vector_env_is_n_single_envs_bit_for_bit_across_autoresets(action):
    n, steps, seed = 5, 15, 40
    venv = VectorEnv(n, RICH, threads=2, action=action, **RICH_OPTIONS)
    singles = [OctorotorEnv(RICH, action=action, **RICH_OPTIONS) for _ in range(n)]
    rng = np.random.default_rng(3)
    actions = [np.stack([venv.single_action_space.low + rng.uniform(0.3, 0.7, venv.single_action_space.shape)
                         * (venv.single_action_space.high - venv.single_action_space.low) for _ in range(n)])
               for _ in range(steps)]
    vobs, _ = venv.reset(seed=seed)
    assert vobs.shape == (n, 16)
    sobs = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
    assert np.array_equal(vobs, np.stack(sobs))
    done = [False] * n
    autoresets = 0
    for k in range(steps):
        obs, rew, term, trunc, info = venv.step(actions[k])
        assert obs.shape == (n, 16) and rew.shape == (n,) and term.dtype == np.bool_ and trunc.dtype == np.bool_
        for i, e in enumerate(singles):
            if done[i]:  # next-step autoreset: the vector env resets it now, ignoring the action
                o, _ = e.reset()
                r, te, tr = 0.0, False, False
                autoresets += 1
            else:
                o, r, te, tr, _ = e.step(actions[k][i])
            assert np.array_equal(obs[i], o), (k, i)
            assert rew[i] == r and term[i] == te and trunc[i] == tr, (k, i)
            assert np.array_equal(venv.states()[i], e.state), (k, i)
            done[i] = te or tr
    assert autoresets >= n  # every vehicle autoreset at least once (6-step episodes)


def test_vector_env_seeds_and_views():
    venv = VectorEnv(3, seed=9, copy=False)
    obs, _ = venv.reset()
    assert not obs.flags.writeable
    assert np.array_equal(obs, VectorEnv(3).reset(seed=[9, 10, 11])[0])
    with pytest.raises(ValueError, match="actions"):
        venv.step(np.zeros((3, 7)))
    with pytest.raises(ValueError, match=r"must have shape \(3, 8\), got \(24,\)"):
        venv.step(np.zeros(24))


def test_vector_env_step_releases_the_gil():
    venv = VectorEnv(512, threads=2, action="position", control_steps=50)
    venv.reset(seed=0)
    actions = np.tile([0.0, 0.0, 1.5, 0.0], (512, 1))
    t0 = time.perf_counter()
    venv.step(actions)
    one = time.perf_counter() - t0
    calls = max(2, int(0.4 / max(one, 1e-4)))
    _check(lambda: [venv.step(actions) for _ in range(calls)])  # test_threads.py's: the loop keeps turning


def test_bad_options_and_configs_name_the_field():
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv(reward={"position": -1})
    assert e.value.pointer == "/reward/position"
    assert str(e.value) == "option /reward/position: must be in [0, 1000000000], got -1"
    with pytest.raises(octosim.ConfigError) as e:
        VectorEnv(2, termination={"max_tilt": 9})
    assert e.value.pointer == "/termination/max_tilt"
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv(action="rates")
    assert e.value.pointer == "/action"
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv({"scenario": "hover", "plant": {"mass": -1}})
    assert e.value.pointer == "/plant/mass" and str(e.value) == "/plant/mass: must be in (0, 1000] kg, got -1 kg"
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv(randomize={"/plant/mass": {"dist": "uniform", "min": 2}})
    assert e.value.pointer.startswith("/randomize/~1plant~1mass")
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv({"scenario": "hover", "controller": {"type": "pid"}}, action="attitude")
    assert e.value.pointer == "/action"
    with pytest.raises(ValueError, match="action"):
        env = OctorotorEnv()
        env.reset(seed=0)
        env.step(np.zeros(4))
    with pytest.raises(ValueError, match="options"):
        OctorotorEnv().reset(options={"x": 1})


def test_our_box():
    b = spaces.Box(0.0, [1.0, 2.0], seed=3)
    assert b.shape == (2,) and b.dtype == np.float64
    assert b.contains(np.array([0.5, 1.5])) and not b.contains(np.array([0.5, 2.5]))
    assert not b.contains(np.zeros(3))
    u = spaces.Box(-np.inf, np.inf, shape=(4,), seed=1)
    assert u.contains(u.sample())


def test_with_gymnasium_installed_it_registers_and_uses_its_spaces(tmp_path):
    # A stand-in for Gymnasium (not a Debian package), in a fresh interpreter: what octosim.env
    # asks of it is register(), Env and spaces.Box.
    pkg = tmp_path / "gymnasium"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(
        "from . import spaces\nregistry = {}\nclass Env:\n    pass\n"
        "def register(id, entry_point, **kw):\n    registry[id] = entry_point\n")
    (pkg / "spaces.py").write_text("from octosim.spaces import Box as _B\nclass Box(_B):\n    pass\n")
    code = ("import gymnasium, octosim.env as e\n"
            "assert gymnasium.registry == {'octosim/Octorotor-v0': 'octosim.env:OctorotorEnv'}, gymnasium.registry\n"
            "env = e.OctorotorEnv()\n"
            "assert isinstance(env, gymnasium.Env)\n"
            "assert type(env.action_space) is gymnasium.spaces.Box\n"
            "assert type(e.VectorEnv(2).single_observation_space) is gymnasium.spaces.Box\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_estimated_rates_follow_the_truth_at_the_thrusts_level():
    # The sensors and the EKF run at every control step, whatever the action level: the gyro's
    # rate is a rotation over one control step, not over the ten of an environment step.
    config = {"scenario": "hover", "initial_state": {"z": 1.5}, "sensors": {"model": "imu_mocap"},
              "estimator": {"type": "ekf"}}
    truth, est = OctorotorEnv(config), OctorotorEnv(config, observation="estimated")
    truth.reset(seed=4)
    est.reset(seed=4)
    rng = np.random.default_rng(0)
    worst, largest = 0.0, 0.0
    for _ in range(30):
        a = HOVER * (1 + 0.3 * rng.uniform(-1, 1, 8))
        o_true, o_est = truth.step(a)[0], est.step(a)[0]
        rates = [7, 9, 11]  # dphi, dtheta, dpsi [rad/s]
        worst = max(worst, float(np.max(np.abs(o_est[rates] - o_true[rates]))))
        largest = max(largest, float(np.max(np.abs(o_true[rates]))))
    assert largest > 0.05, largest  # the vehicle really turns [rad/s]
    assert worst < 0.25 * largest, (worst, largest)


def test_the_state_before_a_reset_is_an_error_not_a_crash():
    with pytest.raises(RuntimeError, match="reset"):
        OctorotorEnv().state
    with pytest.raises(RuntimeError, match="reset"):
        VectorEnv(2).states()


def test_what_an_episode_does_not_fly_is_refused_also_when_drawn():
    with pytest.raises(octosim.ConfigError) as e:
        OctorotorEnv({"scenario": "hover", "fdi": {"enabled": True}})
    assert e.value.pointer == "/fdi/enabled"
    with pytest.raises(octosim.ConfigError) as e:  # the first episode's draws are tried at once
        OctorotorEnv(randomize={"/battery/enabled": {"dist": "choice", "values": [True]}})
    assert e.value.pointer == "/battery/enabled"


def test_two_threads_stepping_one_vector_env_take_turns():
    n, k = 64, 100
    config = {"scenario": "hover", "initial_state": {"z": 1.5}}
    actions = np.full((n, 8), HOVER * 1.01)
    shared = VectorEnv(n, config, threads=2, termination={"max_episode_steps": 10 * k})
    alone = VectorEnv(n, config, threads=2, termination={"max_episode_steps": 10 * k})
    shared.reset(seed=3)
    alone.reset(seed=3)
    workers = [threading.Thread(target=lambda: [shared.step(actions) for _ in range(k)]) for _ in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for _ in range(2 * k):
        alone.step(actions)
    assert np.array_equal(shared.states(), alone.states())
