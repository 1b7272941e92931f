"""Lecture 001's robot learning: gait search, PEGASUS, helicopter hover, obstacle avoidance, biped."""
