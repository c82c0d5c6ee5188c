"""Gymnasium environments: a biped2d character learning to walk.

Registered when ``biped2d`` is imported with gymnasium installed (``pip install
"./python[gym]"``): ``biped2d/Walk-v0`` (human16) and ``biped2d/Walk7-v0`` (biped7), 20 s
episodes at the control rate (240 Hz).

- Action: one value per joint in [-1, 1], scaled by ``action_scale`` (rad). With
  ``assisted=True`` (the default) they are offsets added to the SIMBICON controller's servo
  targets, so zero actions walk; with ``assisted=False`` they are the servo targets themselves.
- Observation (float32): centre-of-mass height (m) and velocity (m/s, x and y), the two foot
  contacts (0 or 1), then every joint's angle (rad) and rate (rad/s).
- Reward per step: forward progress of the centre of mass (m) minus ``effort`` times the mean
  squared action; the episode terminates when the character falls.
- Options: ``terrain`` ("flat", "slope", "stairs" or "random", seeded by ``reset(seed=...)``),
  ``push_force`` (N; a horizontal push of random direction on the push link every
  ``push_every`` s).

``gymnasium.make_vec("biped2d/Walk-v0", num_envs=N)`` steps N copies in one call.
"""

import numpy as np
import gymnasium as gym
from gymnasium import spaces

from ._native import Simulation

TERRAINS = {
    "flat": "",
    "slope": '[terrain]\nkind = "slope"\nstart = 3.0\nangle_deg = 5.0\n',
    "stairs": '[terrain]\nkind = "stairs"\nstart = 3.0\nrise = 0.1\nrun = 0.35\ncount = 10\n',
    "random": '[terrain]\nkind = "random"\nstart = 2.0\nmax_height = 0.04\n'
              'min_length = 0.5\nmax_length = 1.0\n',
}


class WalkEnv(gym.Env):
    """See the module's documentation."""

    metadata = {"render_modes": []}

    def __init__(self, character="human16", terrain="flat", assisted=True, action_scale=None,
                 effort=0.01, push_force=0.0, push_every=2.0):
        if terrain not in TERRAINS:
            raise ValueError(f"terrain must be one of {sorted(TERRAINS)}, got {terrain!r}")
        self.character = character
        self.terrain = terrain
        self.assisted = assisted
        self.action_scale = action_scale if action_scale is not None else (
            0.3 if assisted else 1.5)
        self.effort = effort
        self.push_force = push_force
        self.push_every = push_every
        self._sim = self._open(0)
        self._next_push = push_every
        self._x = 0.0
        n = len(self._sim.joint_names)
        self.action_space = spaces.Box(-1.0, 1.0, (n,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (5 + 2 * n,), np.float32)

    def _open(self, seed):
        text = (f'duration = 60.0\ncharacter = "{self.character}"\ngait = "walk"\n'
                f"seed = {seed}\n{TERRAINS[self.terrain]}")
        return Simulation(text)

    def _observe(self):
        # observation_vector: com x, y, velocity x, y, contacts l, r, fallen, angles, rates.
        v = self._sim.observation_vector()
        observation = np.array(v[1:6] + v[7:], dtype=np.float32)
        return observation, v[0], v[6] > 0.5

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._sim = self._open(int(self.np_random.integers(0, 2**31)))
        self._next_push = self.push_every
        observation, self._x, _ = self._observe()
        return observation, {}

    def step(self, action):
        if self.push_force > 0.0 and self._sim.time >= self._next_push:
            sign = 1.0 if self.np_random.random() < 0.5 else -1.0
            self._sim.push((sign * self.push_force, 0.0), 0.2)
            self._next_push += self.push_every
        # One call: clip, scale, set the targets, step, observe (act's vector: com x, y,
        # velocity x, y, contacts l, r, fallen, angles, rates).
        v, effort = self._sim.act(np.asarray(action, dtype=np.float64).tolist(),
                                  self.action_scale, not self.assisted)
        observation = np.array(v[1:6] + v[7:], dtype=np.float32)
        reward = (v[0] - self._x) - self.effort * effort * self._sim.time_step
        self._x = v[0]
        return observation, reward, v[6] > 0.5, False, {}


def register():
    """Registers the environments with gymnasium (done on import of biped2d)."""
    steps = 20 * 240
    for env_id, character in (("biped2d/Walk-v0", "human16"), ("biped2d/Walk7-v0", "biped7")):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="biped2d.envs:WalkEnv",
                         kwargs={"character": character}, max_episode_steps=steps)
