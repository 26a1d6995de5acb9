# @package _global_
# +experiment=iiwa_reach_sac_pixels with a top-down camera stacked on the side one (6 channels):
# the iiwa's 7 joints swing the arm out of the side view's plane, a depth that view cannot show
# and the top view does. The top camera is framed on the goals' strip, x 0.2-1.0 m:
#   python train.py +experiment=iiwa_reach_sac_2cam
defaults:
  - iiwa_reach_sac_pixels
  - override /cameras: side_top

env:
  camera2:
    eye: [0.5, 0.0, 2.6]  # metres: 2.6 m above the middle of the goals' strip
    target: [0.5, 0.0, 0.0]
