"""The DQN chapter, in reading order: agent.py (the textbook update), replay.py, networks.py, loop.py; fast.py is the speed path (same numbers)."""
