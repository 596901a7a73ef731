# The default: sized so that the whole agent can learn on a 2-core laptop without a GPU.
# See bench/README.md for the measurements behind these numbers. Differences from paper.yaml:
#   32x32 frames (paper 64x64), 3 encoder convs of depth 16 (paper 4 of depth 48), a decoder
#   of 3 sub-pixel layers of depth 16, batch 8 x 32 (paper 50 x 50). RSSM sizes as the paper.
device: cpu
threads: 2
seed: 0

world_model:
  image_size: 32
  encoder: {depth: 16, kernels: [4, 4, 4]}           # 32 -> 15 -> 6 -> 2: embed 2x2x64 = 256
  decoder: {depth: 16, kernels: [5, 6, 6], kind: subpixel}   # 1 -> 5 -> 14 -> 32
  rssm: {deter: 200, hidden: 200, stoch: 16, classes: 16, update_bias: -1.0}   # paper 32 x 32
  embed_head: {layers: 4, units: 400, grad: false}
  kl: {free: 1.0, balance: 0.8, scale: 1.0, free_avg: true}
  loss_scales: {image: 1.0, embed: 1.0}
  opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  batch: 8
  length: 32

replay:
  capacity: 1000000
  chunk: 1000

train_wm:
  log_every: 10
  checkpoint_every: 500
  eval_sequences: 16
  eval_context: 5
  eval_horizon: 15
  holdout: 0.1
  fidelity_every: 1000      # updates between fidelity measurements (RUN/fidelity.jsonl; 0: none)

# The agent, sized for 2 CPU cores (see README "Differences from the paper"): imagination from a
# random subset of 32 replay states and 16 landmarks per update (paper: all B x T states and all
# landmarks), policies and critics of 2 x 256 (paper 4 x 400), landmark and temporal-distance MLPs
# of 2 x 256, ensemble members of 128 hidden units. Strategy numbers as the paper.
agent:
  kind: drstrategy
  actor_critic:
    layers: 2
    units: 256
    min_std: 0.1
    entropy: 1.0e-4
    mean_bound: 0.0      # > 0: penalise pre-tanh action means beyond it (0: off, the paper)
    value_grad: true     # false: actor gradients through the rewards only, not the critic values
    side_by_side: true   # threads >= 2 on CPU: the explorer learns on a second thread meanwhile
    slow_every: 100
    actor_opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
    critic_opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  imagine: {horizon: 15, discount: 0.99, lambda: 0.95, starts: 32}
  landmarks:
    codes: 64
    code_dim: 16
    layers: 2
    units: 256
    decay: 0.99
    eps: 1.0e-5
    commit: 1.0e-4
    resample_every: 200
    opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  highway: {target_offset: 15, knn: 30, knn_scale: 1.0}
  explorer:
    members: 5
    hidden: 128
    landmark_starts: 16
    opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  achiever:
    goal_offset: 15
    focused: true
    td_layers: 2
    td_units: 256
    positives: 256
    negatives: 25
    reward: temporal_distance    # or cosine (LEXA's alternative) or deter (-L2 to the goal's deter)
    td_replay: false             # also fit the temporal distance on real replay pairs
    condition: embed             # or deter: the goal input of the achiever (replay / G-landmark deter)
    value_grad: true             # false: the achiever learns through its rewards only
    reinforce: 0.0               # share of REINFORCE in its actor gradient (0: dynamics, the paper)
    td_opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  strategy:
    strategic_explore: true
    strategic_achieve: true
    curious_every: 1000
    highway_steps_train: 100
    highway_steps_eval: 700
    arrive_mse: 0.07
    goal_warmup: 3
    explore_noise: 0.0
  train:
    seed_frames: 4000
    train_every: 10
    eval_every: 0
    checkpoint_every: 10000
    eval_trials: 0
    replay_chunk: 1000
    fidelity_every: 5000     # frames between imagination-fidelity measurements (0: none)
