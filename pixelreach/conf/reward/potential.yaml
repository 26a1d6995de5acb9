# @package _global_
# Potential-based shaping (Ng et al. 1999): sparse + gamma*Phi(s') - Phi(s), Phi = -distance.
env:
  reward: potential
