"""Training: the config schema, the Hydra apps, the loop, checkpoints, TensorBoard, metrics,
evaluation. Sits on top of pixelreach.env and pixelreach.dqn."""
