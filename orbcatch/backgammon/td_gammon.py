"""TD-Gammon: TD(lambda) self-play with a small MLP over the 198 raw inputs (Tesauro 1992, 1995;
lecture 002, 'approximation of the value-function with a neural network').

The network estimates Y = P(White wins) of a position (Tesauro's single-output TD-Gammon 0.0, no
gammons): 198 inputs -> ``hidden`` sigmoid units -> one sigmoid output.  Both sides play with it,
White picking the legal position of highest Y and Black the lowest.  After each move the weights
follow Sutton's TD(lambda) with eligibility traces (Tesauro 1992, eq. 1; gamma = 1)::

    e_t = lambda e_{t-1} + grad_w Y_t,      w <- w + alpha (Y_{t+1} - Y_t) e_t

with Y_{t+1} replaced by the outcome z (1: White won, 0: Black won) at the end of the game.
No exploration: the dice supply it, as in the original.
"""

from __future__ import annotations

import random
from collections.abc import Callable

import numpy as np
import torch
from torch import nn

from orbcatch.backgammon.board import INITIAL, Position, flip, winner
from orbcatch.backgammon.encoding import BLACK, N_INPUTS, WHITE, encode
from orbcatch.backgammon.moves import legal_plays
from orbcatch.backgammon.players import MAX_PLIES, Player


class TDGammonNet(nn.Module):
    def __init__(self, hidden: int = 40) -> None:
        super().__init__()
        self.hidden = nn.Linear(N_INPUTS, hidden)
        self.out = nn.Linear(hidden, 1)
        for layer in (self.hidden, self.out):  # small random weights, as Tesauro's
            nn.init.uniform_(layer.weight, -0.1, 0.1)
            nn.init.zeros_(layer.bias)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # (n, 198) -> (n,)
        return torch.sigmoid(self.out(torch.sigmoid(self.hidden(x)))).squeeze(-1)


def values(net: TDGammonNet, positions: list[Position], seen_by: int, to_move: int) -> torch.Tensor:
    """Y = P(White wins) of each position (seen by ``seen_by``), ``to_move`` to play next, (n,)."""
    with torch.no_grad():
        return net(torch.from_numpy(encode(positions, seen_by, to_move)))


def network_player(net: TDGammonNet) -> Player:
    """Greedy on Y: White maximises P(White wins), Black minimises it."""
    def choose(position: Position, colour: int, plays: list[Position], rng: random.Random) -> Position:
        y = values(net, plays, colour, BLACK if colour == WHITE else WHITE)
        return plays[int(y.argmax() if colour == WHITE else y.argmin())]
    return choose


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-z))


def self_play_game(net: TDGammonNet, traces: list[np.ndarray], alpha: float, lambda_: float,
                   dice: random.Random, start: Position = INITIAL) -> tuple[int | None, int]:
    """One game of self-play with a TD(lambda) update after every move; (winner colour, plies).

    The loop runs on numpy views of the network's own weights (the same memory: the torch module
    sees every update), with the gradient of Y written out -- backpropagation through the two
    sigmoid layers, ``tests/test_gammon_td.py`` checks it against autograd::

        h = s(W1 x + b1), Y = s(w2 . h + b2);  dY/db2 = Y(1 - Y), dY/dw2 = Y(1 - Y) h,
        dY/db1 = Y(1 - Y) w2 * h(1 - h),       dY/dW1 = outer(dY/db1, x)

    One forward pass per move scores every legal position; the chosen one's Y is Y_{t+1}, and
    its gradient (at the weights that scored it) is the next trace step."""
    W1, b1, W2, b2 = weights(net)

    def gradient(x: np.ndarray, h: np.ndarray, y: float) -> list[np.ndarray]:
        dy = y * (1.0 - y)
        dh = dy * W2[0] * h * (1.0 - h)  # (hidden,)
        return [np.outer(dh, x), dh, dy * h[None, :], np.array([dy], np.float32)]

    def score(positions: list[Position], seen_by: int, to_move: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        X = encode(positions, seen_by, to_move)  # (n, 198)
        H = _sigmoid(X @ W1.T + b1)  # (n, hidden)
        return X, H, _sigmoid(H @ W2[0] + b2[0])  # (n,)

    for e in traces:
        e[...] = 0.0
    p, colour = start, WHITE
    X, H, Y = score([p], WHITE, WHITE)
    for e, g in zip(traces, gradient(X[0], H[0], float(Y[0]))):
        e += g  # e_0 = grad Y_0
    y_t = float(Y[0])
    for ply in range(1, MAX_PLIES + 1):
        plays = list(legal_plays(p, dice.randint(1, 6), dice.randint(1, 6)))
        nxt = BLACK if colour == WHITE else WHITE
        X, H, Y = score(plays, colour, nxt)  # Y of each legal position, the next player to move
        k = int(Y.argmax() if colour == WHITE else Y.argmin())
        done = winner(plays[k]) == 1
        target = (1.0 if colour == WHITE else 0.0) if done else float(Y[k])
        grads = None if done else gradient(X[k], H[k], target)
        for i, (e, w) in enumerate(zip(traces, (W1, b1, W2, b2))):
            w += (alpha * (target - y_t)) * e  # w <- w + alpha (Y_{t+1} - Y_t) e_t
            if grads is not None:
                e *= lambda_
                e += grads[i]  # e_{t+1} = lambda e_t + grad Y_{t+1}
        if done:
            return colour, ply
        p, colour, y_t = flip(plays[k]), nxt, target
    return None, MAX_PLIES


def weights(net: TDGammonNet) -> list[np.ndarray]:
    """W1 (hidden, 198), b1 (hidden,), W2 (1, hidden), b2 (1,): numpy views of the module's parameters."""
    return [p.data.numpy() for p in (net.hidden.weight, net.hidden.bias, net.out.weight, net.out.bias)]


def train(net: TDGammonNet, games: int, *, alpha: float = 0.1, lambda_: float = 0.7, seed: int = 0,
          start: Position = INITIAL, after_game: Callable[[int, int | None, int], None] | None = None) -> None:
    """``games`` games of self-play; ``after_game(game, winner, plies)`` after each (evaluation, logging)."""
    traces = [np.zeros_like(w) for w in weights(net)]
    dice = random.Random(seed)
    for game in range(1, games + 1):
        won, plies = self_play_game(net, traces, alpha, lambda_, dice, start)
        if after_game is not None:
            after_game(game, won, plies)
