"""Agents: each exposes act / update / state_dict, and shares the one loop in orbcatch.loop."""
