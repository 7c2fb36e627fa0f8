"""Agent and PpoModel: decisions on observations, batches, and clear errors."""

import numpy as np
import pytest

import tpg_explain as tx
from conftest import AGENT50, PPO50, STATIC50, fixtures_dir


def observations(count, seed=0):
    """Observations the agents really see: a few episodes of the forest."""
    env = tx.ForestEnv(STATIC50)
    rows = []
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    while len(rows) < count:
        rows.append(obs)
        obs, _, terminated, truncated, _ = env.step(int(rng.integers(0, 10)))
        if terminated or truncated:
            obs, _ = env.reset()
    return np.array(rows)


def test_agent_properties(agent50):
    assert agent50.observation_size == 72
    assert len(agent50.hash) == 64 and agent50.roots[0].startswith("T")
    assert agent50.n_teams > 0 and agent50.n_programs > 0
    assert all(0 <= a < 40 for a in agent50.action_ids)
    doc = agent50.to_dict()
    assert doc["format"] == "tpg-explain-agent"


def test_act_batch_equals_act(agent50):
    rows = observations(300)
    batch = agent50.act_batch(rows)
    assert batch.dtype == np.int64 and batch.shape == (300,)
    assert batch.tolist() == [agent50.act(r) for r in rows]
    assert isinstance(agent50.act(rows[0]), int)
    # float32 and int inputs are converted to float64, as numpy would
    assert agent50.act(rows[0].astype(np.float32).astype(np.float64)) == batch[0]
    assert agent50.act(np.ones(72, dtype=np.int32)) == agent50.act(np.ones(72))
    assert agent50.act(list(rows[1])) == batch[1]
    assert agent50.act_batch(np.empty((0, 72))).shape == (0,)


def test_roots(agent50):
    rows = observations(5)
    assert agent50.act(rows[0], root=0) == agent50.act(rows[0])
    with pytest.raises(tx.ConfigError, match="root 999 does not exist"):
        agent50.act(rows[0], root=999)
    with pytest.raises(tx.ConfigError, match="root 999"):
        agent50.act_batch(rows, root=999)
    with pytest.raises(ValueError, match="root"):
        agent50.act(rows[0], root=-1)


def test_agent_bad_arguments(agent50):
    with pytest.raises(ValueError, match="shape \\(72,\\)"):
        agent50.act(np.zeros(71))
    with pytest.raises(ValueError, match="shape \\(72,\\)"):
        agent50.act(np.zeros((1, 72)))
    with pytest.raises(ValueError, match="\\(m, 72\\)"):
        agent50.act_batch(np.zeros(72))
    with pytest.raises(TypeError, match="real numbers"):
        agent50.act(np.array(["x"] * 72))
    with pytest.raises(TypeError, match="real numbers"):
        agent50.act(np.zeros(72, dtype=complex))
    with pytest.raises(TypeError):
        agent50.act(None)
    with pytest.raises(TypeError, match="path"):
        tx.Agent.load(3)
    with pytest.raises(tx.ConfigError, match="nothing.json"):
        tx.Agent.load("nothing.json")
    with pytest.raises(tx.ConfigError, match=str(STATIC50.name)):
        tx.Agent.load(STATIC50)  # an env config is not an agent


def test_nan_and_inf_observations_decide(agent50):
    obs = np.full(72, np.nan)
    assert 0 <= agent50.act(obs) < 40
    assert 0 <= agent50.act(np.full(72, np.inf)) < 40


def test_import_gegelati():
    fixtures = fixtures_dir()
    if fixtures is None:
        pytest.skip("the GEGELATI fixtures (../shared/fixtures/gegelati) are absent")
    agent = tx.import_gegelati(fixtures / "gegelati_best.dot")
    assert agent.hash == tx.Agent.load(fixtures / "gegelati_best.dot").hash
    assert agent.observation_size == 72
    obs = np.loadtxt(fixtures / "observations.csv", delimiter=",", ndmin=2)
    expected = np.loadtxt(fixtures / "expected_best.csv", delimiter=",", skiprows=1,
                          dtype=np.int64)  # root_index, obs_index, action_id, path_length
    assert obs.shape == (500, 72) and (expected[:, 0] == 0).all()
    # GEGELATI's own decisions on GEGELATI's observations
    assert agent.act_batch(obs)[expected[:, 1]].tolist() == expected[:, 2].tolist()


def test_ppo_model():
    model = tx.PpoModel.load(PPO50)
    assert model.observation_size == 72 and model.nb_actions == 40
    assert model.steps_trained > 0 and model.env["n_lidar_beams"] == 72
    rows = observations(200)
    batch = model.act_batch(rows)
    assert batch.tolist() == [model.act(r) for r in rows]
    with pytest.raises(ValueError, match="shape"):
        model.act(np.zeros(10))
    with pytest.raises(tx.ConfigError, match="nothing.json"):
        tx.PpoModel.load("nothing.json")
    with pytest.raises(tx.ConfigError):
        tx.PpoModel.load(AGENT50)  # a TPG agent is not a PPO model
