"""A student's reward function with a bug: it raises TypeError after 50 steps (tests/test_errors.py)."""

CALLS = {"n": 0}


def reward_with_a_bug(t):
    CALLS["n"] += 1
    if CALLS["n"] > 50:
        return t.score + "1"  # the bug: str + float -> TypeError, in this file, on this line
    return t.score
