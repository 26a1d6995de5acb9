"""The command line: the Hydra apps (app.py), what is checked before Hydra writes anything
(checks.py), and what a resume may continue (resume.py), on the way to training/loop.py."""
