# Tests: a world model that trains in seconds on 16x16 frames. Not for real worlds.
device: cpu
threads: 2
seed: 0

world_model:
  image_size: 16
  encoder: {depth: 8, kernels: [4, 4]}               # 16 -> 7 -> 2: embed 2x2x16 = 64
  decoder: {depth: 8, kernels: [6, 6], kind: subpixel}  # 1 -> 6 -> 16
  rssm: {deter: 64, hidden: 64, stoch: 8, classes: 8, update_bias: -1.0}
  embed_head: {layers: 2, units: 64, grad: false}
  kl: {free: 1.0, balance: 0.8, scale: 1.0, free_avg: true}
  loss_scales: {image: 1.0, embed: 1.0}
  opt: {lr: 1.0e-3, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  batch: 16
  length: 16

replay:
  capacity: 100000
  chunk: 500

train_wm:
  log_every: 10
  checkpoint_every: 100
  eval_sequences: 16
  eval_context: 3
  eval_horizon: 10
  holdout: 0.2
  fidelity_every: 0      # updates between fidelity measurements (RUN/fidelity.jsonl; 0: none)

# A tiny agent for tests: every module, small enough to update in a fraction of a second.
agent:
  kind: drstrategy
  actor_critic:
    layers: 2
    units: 64
    min_std: 0.1
    entropy: 1.0e-4
    mean_bound: 0.0      # > 0: penalise pre-tanh action means beyond it (0: off, the paper)
    value_grad: true     # false: actor gradients through the rewards only, not the critic values
    side_by_side: true   # threads >= 2 on CPU: the explorer learns on a second thread meanwhile
    slow_every: 20
    actor_opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
    critic_opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  imagine: {horizon: 8, discount: 0.99, lambda: 0.95, starts: 64}
  landmarks:
    codes: 8
    code_dim: 8
    layers: 2
    units: 64
    decay: 0.99
    eps: 1.0e-5
    commit: 1.0e-4
    resample_every: 50
    opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  highway: {target_offset: 8, knn: 8, knn_scale: 1.0}
  explorer:
    members: 3
    hidden: 64
    landmark_starts: 0
    opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  achiever:
    goal_offset: 8
    focused: true
    td_layers: 2
    td_units: 64
    positives: 64
    negatives: 8
    reward: temporal_distance    # or cosine (LEXA's alternative) or deter (-L2 to the goal's deter)
    td_replay: false             # also fit the temporal distance on real replay pairs
    condition: embed             # or deter: the goal input of the achiever (replay / G-landmark deter)
    value_grad: true             # false: the achiever learns through its rewards only
    reinforce: 0.0               # share of REINFORCE in its actor gradient (0: dynamics, the paper)
    td_opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  strategy:
    strategic_explore: true
    strategic_achieve: true
    curious_every: 100
    highway_steps_train: 20
    highway_steps_eval: 50
    arrive_mse: 0.07
    goal_warmup: 3
    explore_noise: 0.0
  train:
    seed_frames: 200
    train_every: 10
    eval_every: 0
    checkpoint_every: 1000
    eval_trials: 1
    replay_chunk: 500
    fidelity_every: 0     # frames between imagination-fidelity measurements (0: none)
