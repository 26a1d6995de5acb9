"""Tests of pixelreach.dqn; fake_env.py is the synthetic image env they train on."""
