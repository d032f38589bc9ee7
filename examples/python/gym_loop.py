"""The Gymnasium loop: a random policy over the views not visited yet, and
two environments in parallel (one process each). Run: python examples/python/gym_loop.py"""

import gymnasium as gym
import numpy as np

import focusnbv.gym  # noqa: F401  (registers focusnbv/NextBestView-v0)
from _common import arguments


def make(args, obj):
    return lambda: gym.make("focusnbv/NextBestView-v0", object=obj, nbvs=args.nbvs, sets=args.sets, threads=1)


if __name__ == "__main__":
    args = arguments(__doc__)
    rng = np.random.default_rng(0)

    # one worker process per environment (each its own MuJoCo and OctoMap); made
    # before this process renders anything, so the default context (fork) serves
    # (after an episode here, pass context="spawn")
    envs = gym.vector.AsyncVectorEnv([make(args, args.objects[0]) for _ in range(2)])
    obs, info = envs.reset(seed=[0, 1])
    returns = np.zeros(2)
    for _ in range(args.nbvs):
        actions = [rng.choice(np.flatnonzero(m)) for m in info["action_mask"]]
        obs, reward, terminated, truncated, info = envs.step(np.array(actions))
        returns += reward
    print(f"two environments: returns {np.round(returns, 3).tolist()}")
    envs.close()

    env = make(args, args.objects[0])()
    obs, info = env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        action = rng.choice(np.flatnonzero(info["action_mask"]))
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        done = terminated or truncated
    print(f"one environment: return {total:.3f}, coverage {info['coverage']:.3f}")
    env.close()
