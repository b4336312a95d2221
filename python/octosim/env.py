"""octosim.env: the octorotor as a reinforcement-learning environment, single and batched.

    from octosim.env import OctorotorEnv, VectorEnv
    env = OctorotorEnv(action="attitude", observation="estimated")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    venv = VectorEnv(1024, action="thrusts")        # 1024 vehicles, one C++ call per step
    obs, info = venv.reset(seed=0)                   # vehicle i: OctorotorEnv().reset(seed=0 + i)

Both follow Gymnasium's API (reset → (obs, info); step → (obs, reward, terminated, truncated,
info); action_space, observation_space, metadata, render_mode, close) without importing it; with
Gymnasium installed the spaces are its Boxes and `gymnasium.make("octosim/Octorotor-v0")` works.
The config is a run config (as octosim.run takes it); the options (action, observation,
control_steps, reward, termination, randomize, randomize_seed) are the README's "The environment".
A bad config raises ConfigError with the run config's pointer; a bad option raises ConfigError
whose pointer names the option ("/reward/position").
"""

import numpy as np

from . import _octosim
from . import spaces as _spaces

try:  # Gymnasium is optional: its spaces and base class when it is there, ours otherwise
    import gymnasium as _gym
except ImportError:
    _gym = None

__all__ = ["OctorotorEnv", "VectorEnv", "DEFAULT_CONFIG", "OBSERVATION_NAMES"]

# The hover preset (its wind from 5 s and its gust at 10 s) started at rest at its target, 1.5 m up.
DEFAULT_CONFIG = {"scenario": "hover", "initial_state": {"z": 1.5}}

OBSERVATION_NAMES = ["x", "dx", "y", "dy", "z", "dz", "phi", "dphi", "theta", "dtheta", "psi", "dpsi",
                     "ex", "ey", "ez", "epsi"]

_OPTION_NAMES = ("action", "observation", "control_steps", "reward", "termination", "randomize", "randomize_seed")


def make_box(low, high, shape=None):
    """A float64 Box: Gymnasium's when it is installed, octosim.spaces.Box otherwise."""
    if _gym is not None:
        return _gym.spaces.Box(low=np.asarray(low, dtype=np.float64), high=np.asarray(high, dtype=np.float64),
                               shape=shape, dtype=np.float64)
    return _spaces.Box(low, high, shape=shape, dtype=np.float64)


def _options(kwargs):
    return {k: v for k, v in kwargs.items() if v is not None}


def _core(config, options, n, threads):
    return _octosim._EnvCore(DEFAULT_CONFIG if config is None else config, options, n, threads)


def _single_spaces(core):
    """One vehicle's action and observation spaces, from the core's bounds."""
    return (make_box(core.action_low, core.action_high), make_box(-np.inf, np.inf, shape=(core.obs_size,)))


def _check_reset_options(options):
    if options:
        raise ValueError(f"options: reset takes no options here (the environment's are given when it is made), "
                         f"got {sorted(options)}")


_Base = _gym.Env if _gym is not None else object


class OctorotorEnv(_Base):
    """One octorotor. Each step flies `control_steps` control steps (dt_control each) of the plant,
    with the action held; `dt` is the step's length [s]."""

    metadata = {"render_modes": ["ansi"], "render_fps": 10}

    def __init__(self, config=None, *, action=None, observation=None, control_steps=None, reward=None,
                 termination=None, randomize=None, randomize_seed=None, render_mode=None, seed=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        opts = _options(dict(action=action, observation=observation, control_steps=control_steps, reward=reward,
                             termination=termination, randomize=randomize, randomize_seed=randomize_seed))
        self._core = _core(config, opts, 1, 1)
        self.render_mode = render_mode
        self.dt = self._core.dt
        self.metadata = dict(self.metadata, render_fps=1.0 / self.dt)
        self.options = self._core.options
        self.action_space, self.observation_space = _single_spaces(self._core)
        self._seed = seed
        self._started = False
        self._needs_reset = True
        self._last_reward = 0.0
        self._np_random = None

    @property
    def np_random(self):
        """A NumPy generator seeded by the last reset's seed (for the agent's own draws)."""
        if self._np_random is None:
            self._np_random = np.random.default_rng(self._seed)
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    def reset(self, *, seed=None, options=None):
        """Starts an episode: with `seed`, that seed's episode 0; without, the next episode of the
        last seed (the constructor's, else the config's, at first). Returns (obs, info)."""
        _check_reset_options(options)
        if seed is None and not self._started and self._seed is not None:
            seed = self._seed
        if seed is not None:
            seed = int(seed)
            self._core.reset([seed])
            self._np_random = np.random.default_rng(seed)
        elif not self._started:
            self._core.reset([int(self._core.config["seed"])])
        else:
            self._core.reset_next()
        self._started = True
        self._needs_reset = False
        self._last_reward = 0.0
        return self._core.obs_of(0), {"seed": self._core.seed_of(0), "t": 0.0}

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError("step: the episode has ended (or not begun): call reset()")
        obs, reward, terminated, truncated = self._core.step_one(action)
        self._last_reward = reward
        info = {"t": self._core.time(0)}
        if terminated or truncated:
            self._needs_reset = True
            info["reason"] = self._core.reason(0)
        return obs, reward, terminated, truncated, info

    def render(self):
        if self.render_mode != "ansi":
            return None
        s = self._core.state(0)
        return (f"t={self._core.time(0):.3f} s  x={s[0]:+.3f} y={s[2]:+.3f} z={s[4]:+.3f} m  "
                f"phi={s[6]:+.3f} theta={s[8]:+.3f} psi={s[10]:+.3f} rad  reward={self._last_reward:.4f}")

    if _gym is None:  # gymnasium.Env has these
        spec = None

        @property
        def unwrapped(self):
            return self

    @property
    def state(self):
        """The plant's true state (x, dx, …, psi, dpsi, then the eight rotor states)."""
        return self._core.state(0)

    @property
    def config(self):
        """The complete run config the episodes start from (before the draws)."""
        return self._core.config

    def close(self):
        self._core = None

    def __repr__(self):
        return f"<octosim.env.OctorotorEnv action={self.options['action']} observation={self.options['observation']}>"


class VectorEnv:
    """n octorotors stepped in one C++ call on `threads` threads with the GIL released.

    obs is n × 16, rewards, terminated and truncated n-vectors. A vehicle whose episode ended at one
    step is reset at the next (Gymnasium 1.x next-step autoreset, metadata["autoreset_mode"]): its
    action is ignored there, its observation is the new episode's first, its reward 0. With
    copy=False the arrays returned are read-only views that the next step overwrites.
    """

    metadata = {"render_modes": [], "autoreset_mode": "NextStep"}

    def __init__(self, n, config=None, *, threads=2, copy=True, seed=None, action=None, observation=None,
                 control_steps=None, reward=None, termination=None, randomize=None, randomize_seed=None):
        opts = _options(dict(action=action, observation=observation, control_steps=control_steps, reward=reward,
                             termination=termination, randomize=randomize, randomize_seed=randomize_seed))
        self._core = _core(config, opts, int(n), int(threads))
        self.num_envs = int(n)
        self.copy = copy
        self.render_mode = None
        self.dt = self._core.dt
        self.options = self._core.options
        self.single_action_space, self.single_observation_space = _single_spaces(self._core)
        a = self.single_action_space
        self.action_space = make_box(np.broadcast_to(a.low, (self.num_envs,) + a.shape),
                                     np.broadcast_to(a.high, (self.num_envs,) + a.shape))
        self.observation_space = make_box(-np.inf, np.inf, shape=(self.num_envs, self._core.obs_size))
        self._seed = seed
        self._started = False
        self._obs, self._reward = self._core.obs, self._core.reward
        self._terminated, self._truncated = self._core.terminated, self._core.truncated

    def reset(self, *, seed=None, options=None):
        """seed: an int (vehicle i gets seed + i) or one per vehicle; None: every vehicle's next
        episode (the constructor's seed, else the config's seed + i, at first)."""
        _check_reset_options(options)
        if seed is None and not self._started and self._seed is not None:
            seed = self._seed
        if seed is None and not self._started:
            seed = int(self._core.config["seed"])
        if seed is None:
            self._core.reset_next()
        elif np.ndim(seed) == 0:
            self._core.reset([int(seed) + i for i in range(self.num_envs)])
        else:
            self._core.reset([int(s) for s in seed])
        self._started = True
        return self._out(self._obs), {}

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step: call reset() first")
        self._core.step(actions)
        return (self._out(self._obs), self._out(self._reward), self._out(self._terminated),
                self._out(self._truncated), {})

    def _out(self, a):
        return a.copy() if self.copy else a

    def states(self):
        """Every vehicle's true plant state, n × 20 (x, dx, …, psi, dpsi, then the eight rotor states)."""
        return self._core.states()

    def close(self):
        self._core = None

    def __repr__(self):
        return f"<octosim.env.VectorEnv n={self.num_envs} action={self.options['action']}>"


if _gym is not None:
    try:
        _gym.register(id="octosim/Octorotor-v0", entry_point="octosim.env:OctorotorEnv")
    except Exception:  # already registered (a reload), or an older Gymnasium's signature
        pass
