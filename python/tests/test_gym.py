"""focusnbv.gym: the environment passes Gymnasium's checker, is seeded, and
runs under AsyncVectorEnv with one process (and one MuJoCo and OctoMap) per worker."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import focusnbv.gym  # noqa: E402,F401  (registers the environment)
from conftest import SMALL  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402


def make(cache_dir, **kw):
    return gym.make(focusnbv.gym.ENV_ID, object="table", nbvs=2, sets=dict(SMALL), threads=1, cache_dir=cache_dir,
                    **kw)


def test_check_env_passes(cache_dir):
    env = make(cache_dir)
    check_env(env.unwrapped)
    env.close()


def test_an_episode_rewards_coverage_and_a_seed_repeats_it(cache_dir):
    env = make(cache_dir, time_cost=0.001)
    runs = []
    for _ in range(2):
        obs, info = env.reset(seed=7)
        assert env.observation_space.contains(obs)
        assert info["action_mask"].sum() == env.action_space.n
        rewards, done = [], False
        while not done:
            a = int(np.argmax(obs["gains"]))
            obs, r, terminated, truncated, info = env.step(a)
            rewards.append(r)
            done = terminated or truncated
        assert terminated and not truncated and info["complete"]
        step = info["step"]
        assert "t_comp_s" not in step and step["nbv"] == 2
        runs.append((rewards, obs["occupancy"].copy(), info["coverage"]))
    assert runs[0][0] == runs[1][0] and (runs[0][1] == runs[1][1]).all()
    rewards, _, coverage = runs[0]
    # the rewards are the coverage gains less the time cost
    ep = env.unwrapped.episode
    steps = ep.steps
    expected = [steps[k]["coverage"] - steps[k - 1]["coverage"] - 0.001 * steps[k]["t_exec_s"] for k in (1, 2)]
    assert np.allclose(rewards, expected, rtol=0, atol=1e-12) and coverage == steps[-1]["coverage"]
    env.close()


def test_a_revisit_costs_the_penalty_and_moves_nothing(cache_dir):
    env = make(cache_dir, revisit_penalty=0.25, max_steps=3)
    obs, info = env.reset(seed=0)
    obs, r, te, tr, info = env.step(3)
    t = env.unwrapped.episode.sim_time_s
    obs, r, te, tr, info = env.step(3)
    assert r == -0.25 and not te and not tr and env.unwrapped.episode.sim_time_s == t
    obs, r, te, tr, info = env.step(3)
    assert tr and not te  # max_steps actions
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(10_000)
    with pytest.raises(TypeError, match="action"):
        env.step(2.5)
    # unseeded resets take the next seeds of the environment's stream
    seeds = []
    for _ in range(2):
        env.reset()
        seeds.append(env.unwrapped.episode.result()["seed"])
    assert seeds[0] != seeds[1]
    env.reset(seed=5, options={"object": "chair"})
    assert env.unwrapped.episode.result()["object"] == "chair"
    env.reset(seed=5)
    assert env.unwrapped.episode.result()["object"] == "table"  # options hold for one episode
    env.close()


VECTOR = """
import sys, numpy as np, gymnasium as gym, focusnbv.gym

def make():
    return gym.make(focusnbv.gym.ENV_ID, object="table", nbvs=2, sets={sets!r}, threads=1, cache_dir={cache!r})

if __name__ == "__main__":
    # the default context (fork on Linux): the parent's spaces come from the
    # settings alone, so no renderer exists before the workers fork
    envs = gym.vector.AsyncVectorEnv([make, make])
    obs, info = envs.reset(seed=[1, 2])
    pids = set(envs.call("worker_pid"))
    for _ in range(2):
        obs, r, te, tr, info = envs.step(np.array([int(np.argmax(g)) for g in obs["gains"]]))
    print(obs["occupancy"].shape[0], bool(te.all()), len(pids), flush=True)
    envs.close()
"""


def test_async_vector_env_runs_two_workers_each_its_own_process(cache_dir, tmp_path):
    import subprocess
    import sys

    script = tmp_path / "vector.py"
    script.write_text(VECTOR.format(sets=dict(SMALL), cache=cache_dir))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["2", "True", "2"], out.stdout + out.stderr
