# @package _global_
# Every agent component for small pixel budgets on: frame stacking, n-step returns, a dueling
# head, DrQ's random shift and prioritized replay. Remove one with +components=no_<name>.
agent:
  frame_stack: 2       # frames stacked as channels (a moving target's velocity shows)
  n_step: 3            # agent steps of reward before bootstrapping
  dueling: true        # Q = V + A - mean(A)
  augment_shift: 2     # pixels of random shift (DrQ uses 4 at 84x84; 64x64 frames take ~3)
  prioritized: true    # proportional prioritized replay
