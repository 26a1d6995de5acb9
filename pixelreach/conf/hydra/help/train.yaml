# @package hydra.help
# train's --help: what it does, examples, the presets, the groups; every key is in
# docs/config-reference.md (tests/test_cli_help.py checks each preset is listed here).
app_name: train
header: ""
footer: ""
template: |-
  ${called_as:} trains an agent to reach a tube with a simulated robot arm (PyBullet), from
  64x64 camera frames (DQN) or the arm's state (SAC, TD3), and writes the run (checkpoint.pt,
  results.json, train.log, TensorBoard events) to outputs/runs/<time>/. With no arguments it
  trains the report's pixel DQN for 300 episodes.

  Any setting is key=value (lr=0.01, train.episodes=20 to shorten any command), a group's
  option group=option (agent=sac, objective=gripper), a preset +experiment=<name>.

  == Examples ==
    ${called_as:} +experiment=debug                     a few seconds' smoke test
    ${called_as:} objective=gripper train.episodes=50   the DQN, gripper objective, shortened
    ${called_as:} +experiment=reach_sac reward=shaped   SAC reaching on the torque arm
    ${called_as:} +experiment=iiwa_touch                the 7-DoF KUKA iiwa (env.robot=iiwa)
    ${called_as:} -m lr=0.1,0.01,0.001 seed=0,1         a sweep, one job per combination
    ${called_as:} train.resume=<run dir> train.episodes=600   continue a run further

  == Presets (+experiment=<name>) ==
    debug              a tiny DQN run for smoke tests
    debug_sac          a tiny SAC run on the torque arm (agent=td3 after it for TD3)
    report             the report's exact values (section 3.b, Table 1)
    original           the original agent, its bugs and all
    lr_study           the report's Table 3: lr 0.1, 0.01, 0.001, 5 trials each (-m)
    quirks             each fix of the original agent alone, both objectives (-m)
    tune               an Optuna search of the DQN's settings (-m; pip install -e .[tune])
    task_1d            the tube's x drawn per episode, judged on 20 held-out placements
    task_moving        a target sliding along x (use frame stacking or the LSTM)
    task_2d            the report's 2-D field: an annulus of targets, 3 joints, two cameras
    task_2d_oracle     the 2-D field's DQN reading the state, not frames
    task_2d_tuned      the 2-D field from pixels with the oracle's learner
    task_2d_wrist      task_2d_tuned with a wrist camera instead of the top view
    reach_sac          SAC reaching on the torque arm's point task (state)
    reach_td3          TD3 beside reach_sac (same env, nets and replay)
    reach_sac_pixels   SAC reaching from the camera alone, DrQ-style
    touch_sac_pixels   SAC touching the tube with the gripper, from the camera
    arm4_task_1d       the 4-DoF arm (a wrist) on task_1d's randomized tube
    iiwa_touch         the 7-DoF KUKA iiwa touching the tube, 14 discrete moves
    iiwa_touch_oracle  iiwa_touch's DQN reading the state, not frames
    iiwa_moving        the iiwa and a tube sliding along x, 3 frames stacked
    iiwa_reach_sac_pixels  SAC on the iiwa's point task from the camera, 7 torques
    iiwa_reach_sac_oracle  iiwa_reach_sac_pixels's SAC reading the state, not frames
    iiwa_reach_sac_2cam    iiwa_reach_sac_pixels with a top camera beside the side one

  == Configuration groups ==
  $APP_CONFIG_GROUPS

  Every key, its default and its bound: docs/config-reference.md; the config a command
  composes: ${called_as:} --cfg job [overrides]. Hydra's own flags: ${called_as:} --hydra-help.
