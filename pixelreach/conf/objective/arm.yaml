# @package _global_
# Objective 1: any part of the arm touches the tube (rubric: 90 %).
env:
  objective: arm
