"""The Gymnasium environments: they pass gymnasium's env_checker, zero actions walk (the
SIMBICON-assisted mode's baseline), a fall terminates, seeds reproduce an episode, and the
vectorised form steps N copies in one call. Needs ``pip install "./python[gym]"``."""

import unittest

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import biped2d  # noqa: F401  (registers the environments)
from biped2d.envs import WalkEnv

IDS = ("biped2d/Walk-v0", "biped2d/Walk7-v0")


class Environments(unittest.TestCase):
    def test_every_environment_passes_the_env_checker(self):
        for env_id in IDS:
            with self.subTest(env=env_id):
                env = gym.make(env_id)
                check_env(env.unwrapped, skip_render_check=True)
                env.close()
        for terrain in ("slope", "stairs", "random"):
            with self.subTest(terrain=terrain):
                check_env(WalkEnv(terrain=terrain, push_force=150.0), skip_render_check=True)

    def test_zero_actions_walk_forwards_with_the_controller(self):
        env = gym.make("biped2d/Walk7-v0")
        obs, _ = env.reset(seed=1)
        self.assertEqual(obs.shape, env.observation_space.shape)
        total, steps = 0.0, 0
        for _ in range(5 * 240):
            obs, reward, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
            total += reward
            steps += 1
            if terminated or truncated:
                break
        self.assertEqual(steps, 5 * 240, "no fall in 5 s")
        self.assertGreater(total, 2.0, "metres forward in 5 s")

    def test_direct_targets_without_the_controller_fall_and_terminate(self):
        env = WalkEnv(character="biped7", assisted=False)
        env.reset(seed=0)
        for step in range(10 * 240):
            _, _, terminated, _, _ = env.step(np.zeros(env.action_space.shape))
            if terminated:
                break
        self.assertTrue(terminated, "a frozen pose does not walk")
        self.assertLess(step, 10 * 240 - 1)

    def test_the_same_seed_gives_the_same_episode(self):
        def episode(seed):
            env = WalkEnv(terrain="random", push_force=200.0)
            obs, _ = env.reset(seed=seed)
            rng = np.random.default_rng(7)
            trace = [obs]
            for _ in range(600):
                obs, *_ = env.step(rng.uniform(-0.2, 0.2, env.action_space.shape))
                trace.append(obs)
            return np.array(trace)

        self.assertTrue(np.array_equal(episode(3), episode(3)))
        self.assertFalse(np.array_equal(episode(3), episode(4)))

    def test_a_vector_of_environments_steps_in_one_call(self):
        envs = gym.make_vec("biped2d/Walk-v0", num_envs=4, vectorization_mode="sync")
        obs, _ = envs.reset(seed=0)
        self.assertEqual(obs.shape, (4,) + envs.single_observation_space.shape)
        obs, rewards, terminated, truncated, _ = envs.step(np.zeros((4,) + envs.single_action_space.shape))
        self.assertEqual(rewards.shape, (4,))
        self.assertFalse(terminated.any())
        envs.close()


if __name__ == "__main__":
    unittest.main()
