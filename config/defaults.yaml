# Every field of a run config with its default: the paper's sizes and choices (DreamerV2 world
# model as in Dr. Strategy's official code; reference.md). The presets in this folder (cpu,
# paper, tiny) hold only their differences from this file; a preset or run config given as a path
# elsewhere is read whole. --set a.b.c=value overrides any field.
device: cpu          # cpu, or cuda / cuda:N with a CUDA build of libtorch
threads: 2           # torch intra-op threads
seed: 0

world_model:
  image_size: 64
  compass: false       # true: the odometry's heading beside the image (not the paper; docs/options.md)
  compass_dropout: 0.0 # share of training sequences fed without their heading, as goal images are (docs/options.md)
  encoder: {depth: 48, kernels: [4, 4, 4, 4], frames: 1}   # 64 -> 31 -> 14 -> 6 -> 2: embed 2x2x384 = 1536; frames 2: each frame beside the one before (world-model experiment)
  decoder: {depth: 48, kernels: [5, 5, 6, 6], kind: conv_transpose, linear_start: false, channels: []}   # 1 -> 5 -> 13 -> 30 -> 64; linear_start: the first layer as one linear map (docs/options.md); channels: per layer but the last ([]: from depth)
  rssm: {deter: 200, hidden: 200, stoch: 32, classes: 32, update_bias: -1.0, discrete: true}   # discrete false: Gaussian latents (DreamerV1; docs/options.md)
  embed_head: {layers: 4, units: 400, grad: false}
  kl: {free: 1.0, balance: 0.8, scale: 1.0, free_avg: true, overshoot: 1, overshoot_scale: 1.0}  # overshoot 1: none, as the paper
  loss_scales: {image: 1.0, embed: 1.0, prior_image: 0.0, prior_embed: 0.0, inverse: 0.0, compass: 10.0}  # prior_*, inverse: 0 as the paper (docs/options.md)
  opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  batch: 50
  length: 50

replay:
  capacity: 1000000
  chunk: 1000          # steps per replay chunk file (RUN/replay/), for drs train, train-wm and the trainer node

train_wm:
  log_every: 10
  checkpoint_every: 1000
  eval_sequences: 16
  eval_context: 5
  eval_horizon: 15
  holdout: 0.1
  fidelity_every: 1000      # updates between fidelity measurements (RUN/fidelity.jsonl; 0: none)

# Dr. Strategy's agent with the paper's / official code's numbers (reference.md).
agent:
  kind: drstrategy
  actor_critic:
    layers: 4
    units: 400
    min_std: 0.1
    dist: clipped        # or truncated: the Normal truncated to (-1, 1), DreamerV2's and the official code's
    entropy: 1.0e-4
    mean_bound: 0.0      # > 0: penalise pre-tanh action means beyond it (0: off, the paper)
    value_grad: true     # false: actor gradients through the rewards only, not the critic values
    side_by_side: false  # the policies one after the other: side by side needs > 24 GB at these sizes
    slow_every: 100
    actor_opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
    critic_opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  imagine: {horizon: 15, discount: 0.99, lambda: 0.95, starts: 0}   # 0: every B x T posterior state
  landmarks:
    codes: 64                  # 128 for 25-room, maze 15x15 and kitchen
    code_dim: 16
    layers: 4
    units: 400
    decay: 0.99
    eps: 1.0e-5
    commit: 1.0e-4
    resample_every: 200
    opt: {lr: 8.0e-5, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  highway: {target_offset: 15, knn: 30, knn_scale: 1.0, knn_block: 4096}  # knn_block: distance rows at a time (0: one matrix)
  explorer:
    members: 5
    hidden: 0                  # 0: the embedding size (1536)
    landmark_starts: 0         # 0: every landmark
    opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  achiever:
    goal_offset: 15
    focused: true
    td_layers: 4
    td_units: 400
    positives: 256
    negatives: 25
    reward: temporal_distance    # or cosine (LEXA's alternative) or deter (-L2 to the goal's deter)
    td_replay: false             # also fit the temporal distance on real replay pairs
    td_imagined: true            # false (needs td_replay): fit it on the replay pairs only
    condition: embed             # or deter: the goal input of the achiever (replay / G-landmark deter)
    goal_embed: encoder          # or predicted: a goal's embedding as the embedding head predicts it
    value_grad: true             # false: the achiever learns through its rewards only
    reinforce: 0.0               # share of REINFORCE in its actor gradient (0: dynamics, the paper)
    replay_bc: 0.0               # weight of hindsight behaviour cloning on real replay (0: the paper)
    distill: 0.0                 # weight of cloning the gradient planner's plans in imagination (0: the paper)
    distill_starts: 8            # distill: imagination starts planned from per update
    planner: policy              # or cem / gradient: act by searching action sequences in imagination
    plan_candidates: 64          # cem: action sequences per round (gradient: a quarter of it)
    plan_iters: 8                # gradient: Adam steps per search
    plan_lr: 0.3                 # gradient: their learning rate (pre-tanh actions)
    plan_warm: false             # true: each step's search starts from the last plan, shifted (docs/options.md)
    plan_target: deter           # or embed / near_embed: what the achiever's planner brings near the goal (docs/options.md)
    near_embed_distance: 6.0     # near_embed: below this L2 distance of the frame's embedding to the goal image's, embed
    imagine_sample: true         # false: the achiever imagines with the latent's mode, not draws
    td_opt: {lr: 3.0e-4, eps: 1.0e-5, clip: 100.0, wd: 1.0e-6}
  strategy:
    strategic_explore: true
    strategic_achieve: true
    curious_every: 1000        # T_F (maze 7x7: 500, kitchen: 150)
    highway_steps_train: 100   # T_L while exploring (maze 15x15: 200, kitchen: 25)
    highway_steps_eval: 700    # T_L at test time (9-room 700, 25-room 500, maze 300/700)
    arrive_mse: 0.07
    goal_warmup: 3
    goal_headings: 0           # with world_model.compass: headings tried to encode a goal image (0: a zero heading)
    explore_noise: 0.0
    unstick: 0                 # exploring: still-image steps before a held random action (0: off, the paper)
    unstick_steps: 10          # steps that random action is held
  route:                       # goal mode's way to the goal's room (docs/options.md; not the paper)
    mode: highway              # or graph: hop by hop over a graph of replay states, planned
    planner: gradient          # graph: the search that drives each hop (cem / gradient)
    nodes: 128                 # graph: k-means centres of the replay's posterior deters (64: hand-over 9.6 units off, 128: 3.6; docs/experiments.md 2026-12-24)
    sequences: 1024            # graph: replay windows observed to build it
    min_edge: 2                # graph: transitions that make an edge
    iters: 20                  # graph: Lloyd rounds
    warmup: 5                  # graph: steps at each window's start left out (the posterior settling)
    explore: false             # graph: exploring's highway phase over the graph too
    rebuild_every: 5000        # graph + explore: frames between rebuilds in drs train
    goal: latent               # graph: or replay / node: the replay state whose frame looks most like it places the goal (node: its node only)
    finish: achiever           # graph, goal replay|node: or path: the last leg over the goal node's replay states (docs/options.md)
    path_lookahead: 3          # finish path: the subgoal this many states ahead
    path_reach: 1              # finish path: the states of nodes up to this many hops into the goal's node too
    path_link: 3.0             # finish path: frames embedded within this L2 distance are one place
    path_patience: 0           # finish path: steps without getting nearer before the frontier's edge is dropped (0: never)
    hop_patience: 0            # graph: steps with no node nearer the target before the hop out of the nearest node reached is dropped and the route replanned (0: never)
  train:
    seed_frames: 4000          # maze 1000, kitchen 2500
    seed_repeat: 1             # steps each seed frame's random action is held (1: the paper's)
    train_every: 10
    eval_every: 0
    checkpoint_every: 25000
    checkpoint_seconds: 60     # also every minute of wall time: a kill -9 loses about a minute at most
    eval_trials: 0             # 0: the world's (3; kitchen 10)
    fidelity_every: 25000     # frames between imagination-fidelity measurements (0: none)
