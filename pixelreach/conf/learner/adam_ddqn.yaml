# @package _global_
# A learner for the harder tasks, in place of the report's (RMSprop 0.01, no target network,
# epsilon at its floor after ~1,000 steps): Adam, Double DQN with a target network, a slower
# epsilon decay, a longer horizon and a larger replay.
#   python train.py +experiment=task_2d +components=all +learner=adam_ddqn
lr: 0.0005             # Adam's step size
agent:
  optimizer: Adam
  target_update: 1000  # updates between hard syncs of the target network
  double_dqn: true     # the online net picks the next action, the target net values it
  eps_decay: 5000      # agent steps: epsilon's time constant (about 150 episodes of task_2d)
  gamma: 0.95          # per agent step: a horizon of about 20 steps
  replay_size: 30000 # transitions (the whole of about 1,000 episodes)
