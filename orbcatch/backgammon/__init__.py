"""Lecture 002's TD-Gammon: a backgammon rules engine and TD(lambda) self-play."""
