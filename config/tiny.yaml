# Tests: a world model that trains in seconds on 16x16 frames. Not for real worlds.
world_model:
  image_size: 16
  encoder: {depth: 8, kernels: [4, 4]}  # 16 -> 7 -> 2: embed 2x2x16 = 64
  decoder: {depth: 8, kernels: [6, 6], kind: subpixel}  # 1 -> 6 -> 16
  rssm: {deter: 64, hidden: 64, stoch: 8, classes: 8}
  embed_head: {layers: 2, units: 64}
  opt: {lr: 0.001}
  batch: 16
  length: 16
replay:
  capacity: 100000
  chunk: 500
train_wm:
  checkpoint_every: 100
  eval_context: 3
  eval_horizon: 10
  holdout: 0.2
  fidelity_every: 0  # updates between fidelity measurements (RUN/fidelity.jsonl; 0: none)
# A tiny agent for tests: every module, small enough to update in a fraction of a second.
agent:
  actor_critic:
    layers: 2
    units: 64
    side_by_side: true  # threads >= 2 on CPU: the explorer learns on a second thread meanwhile
    slow_every: 20
    actor_opt: {lr: 0.0003}
    critic_opt: {lr: 0.0003}
  imagine: {horizon: 8, starts: 64}
  landmarks:
    codes: 8
    code_dim: 8
    layers: 2
    units: 64
    resample_every: 50
    opt: {lr: 0.0003}
  highway: {target_offset: 8, knn: 8}
  explorer:
    members: 3
    hidden: 64
  achiever:
    goal_offset: 8
    td_layers: 2
    td_units: 64
    positives: 64
    negatives: 8
  strategy:
    curious_every: 100
    highway_steps_train: 20
    highway_steps_eval: 50
  train:
    seed_frames: 200
    checkpoint_every: 1000
    eval_trials: 1
    fidelity_every: 0  # frames between imagination-fidelity measurements (0: none)
