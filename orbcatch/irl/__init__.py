"""Lecture 002's inverse reinforcement learning: LP IRL, apprenticeship learning, maximum-entropy IRL."""
