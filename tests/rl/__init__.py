"""Tests of pixelreach.rl; reference_*.py are frozen copies of the replays it replaced."""
