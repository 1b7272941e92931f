"""Command-line tools: sanity checks, debugging, play, play against an agent, evaluate, sweep report."""
