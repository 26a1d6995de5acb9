# @package _global_
# The original's accuracy printout as the headline: cumulative, win = final reward >= K.
train:
  original_accuracy: true
