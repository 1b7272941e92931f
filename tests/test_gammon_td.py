"""TD-Gammon: the 198-unit encoding by hand, the hand-written gradient against autograd, the players,
and the train.py front door (a tiny run; an illegal start position refused before any work)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from orbcatch.backgammon.board import INITIAL, flip
from orbcatch.backgammon.encoding import BLACK, WHITE, encode
from orbcatch.backgammon.moves import legal_plays
from orbcatch.backgammon.players import heuristic_player, heuristic_score, match, random_player
from orbcatch.backgammon.td_gammon import TDGammonNet, network_player, train, weights
from orbcatch.errors import ConfigError
from orbcatch.training import train as train_cfg


def test_tesauro_encoding_of_the_opening():
    x = encode([INITIAL], WHITE, WHITE)[0]
    assert x.shape == (198,) and x.sum() == pytest.approx(2 * (3 + 3 + 3.5 + 3.5) + 1)
    # White's point 24 holds 2 -> [1, 1, 0, 0]; point 6 holds 5 -> [1, 1, 1, (5 - 3) / 2]
    assert x[4 * 23:4 * 24].tolist() == [1, 1, 0, 0] and x[4 * 5:4 * 6].tolist() == [1, 1, 1, 1.0]
    # Black's 5 on White's point 19 (Black's 6) -> [1, 1, 1, 1]; no bar, nothing off; White to move
    assert x[96 + 4 * 18:96 + 4 * 19].tolist() == [1, 1, 1, 1.0]
    assert x[192:196].tolist() == [0, 0, 0, 0] and x[196:].tolist() == [1, 0]
    # the same position seen by Black is White's view turned over
    p = legal_plays(INITIAL, 6, 5)
    q = next(iter(p))
    assert (encode([q], BLACK, WHITE) == encode([flip(q)], WHITE, WHITE)).all()


def test_the_hand_written_gradient_is_autograds():
    torch.manual_seed(0)
    net = TDGammonNet(7)
    W1, b1, W2, b2 = weights(net)
    x = encode([flip(INITIAL)], BLACK, WHITE)[0]
    y = net(torch.from_numpy(x[None]))[0]
    y.backward()
    h = 1 / (1 + np.exp(-(W1 @ x + b1)))
    dy = y.item() * (1 - y.item())
    dh = dy * W2[0] * h * (1 - h)
    for mine, param in zip([np.outer(dh, x), dh, dy * h[None], np.array([dy])], net.parameters()):
        assert mine == pytest.approx(param.grad.numpy(), rel=1e-4, abs=1e-7)


def test_self_play_updates_the_weights_and_is_deterministic():
    def run() -> list[np.ndarray]:
        torch.manual_seed(0)
        net = TDGammonNet(10)
        before = [w.copy() for w in weights(net)]
        train(net, 2, seed=3)
        return [a - b for a, b in zip(weights(net), before)]

    first, second = run(), run()
    assert all(np.abs(d).max() > 0 for d in first)
    assert all((a == b).all() for a, b in zip(first, second))


def test_players_against_each_other_on_fixed_dice():
    heuristic = match(heuristic_player, random_player, 10, 7)
    assert heuristic["win_rate"] >= 0.8 and heuristic == match(heuristic_player, random_player, 10, 7)
    # the heuristic prefers hitting: a hit adds the blot's pips to the opponent's count
    p = legal_plays(INITIAL, 6, 5)
    assert max(p, key=heuristic_score) in p
    untrained = match(network_player(TDGammonNet(10)), random_player, 4, 7)
    assert untrained["games"] == 4 and untrained["plies_per_game"] > 10


def test_train_py_front_door_writes_a_run_directory(tmp_path, compose_cfg):
    cfg = compose_cfg(["env=gammon", "agent=gammon_td_lambda", "agent.games=2", "agent.eval_every=1",
                       "agent.eval_games=2", "agent.hidden=10", "agent.opponents=[heuristic]"], tmp_path)
    score = train_cfg(cfg)
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"] == result["win_rate_vs_heuristic"]
    assert [row["games_trained"] for row in result["history"]] == [0, 1, 2] and result["games_per_second"] > 0
    assert (tmp_path / "win_rate.png").stat().st_size > 5000 and list((tmp_path / "tb").glob("events.*"))
    state = torch.load(tmp_path / "td_gammon.pt", weights_only=True)
    assert state["hidden.weight"].shape == (10, 198)


@pytest.mark.parametrize("overrides, match_", [
    (["env.start_position=[0,16,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]"], "the mover has 16 checkers"),
    (["env.start_position=[1,2,3]"], "3 entries; allowed: 26 integers"),
    (["agent.lambda_=1.5"], r"agent.lambda_ = 1.5: must lie in \[0, 1\]"),
    (["agent.eval_games=3"], "must be even"),
    (["agent.opponents=[random,gnubg]"], "'gnubg' is unknown; allowed: random, heuristic"),
])
def test_bad_input_is_one_line_before_any_work(overrides, match_, tmp_path, compose_cfg):
    run = tmp_path / "run"
    with pytest.raises(ConfigError, match=match_) as err:
        train_cfg(compose_cfg(["env=gammon", "agent=gammon_td_lambda"] + overrides, run))
    assert "\n" not in str(err.value) and not run.exists()
