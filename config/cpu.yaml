# The default: sized so that the whole agent can learn on a 2-core laptop without a GPU, and
# what made it reach goals there (README "Differences from the paper" names each departure with
# its measured effect; docs/experiments.md has the measurements). Differences from paper.yaml:
#   32x32 frames (paper 64x64), 3 encoder convs of depth 16 (paper 4 of depth 48), a decoder
#   of 3 sub-pixel layers (a linear start, 64 and 32 channels), batch 8 x 32 (paper 50 x 50),
#   16 x 16 latents, learning rate 1e-3 (paper 3e-4), the robot's heading as a second input.
world_model:
  image_size: 32
  encoder: {depth: 16, kernels: [4, 4, 4]}  # 32 -> 15 -> 6 -> 2: embed 2x2x64 = 256
  decoder: {depth: 16, kernels: [5, 6, 6], kind: subpixel, linear_start: true, channels: [64, 32]}  # 1 -> 5 -> 14 -> 32
  rssm: {stoch: 16, classes: 16}  # paper 32 x 32
  compass: true  # the heading (odometry yaw) beside the image: the world-aligned view never shows it
  opt: {lr: 1.0e-3}
  batch: 8
  length: 32
train_wm:
  checkpoint_every: 500
# The agent, sized for 2 CPU cores (see README "Differences from the paper"): imagination from a
# random subset of 32 replay states and 16 landmarks per update (paper: all B x T states and all
# landmarks), policies and critics of 2 x 256 (paper 4 x 400), landmark and temporal-distance MLPs
# of 2 x 256, ensemble members of 128 hidden units. Strategy numbers as the paper.
agent:
  actor_critic:
    layers: 2
    units: 256
    side_by_side: true  # threads >= 2 on CPU: the explorer learns on a second thread meanwhile
  imagine: {starts: 32}
  landmarks:
    layers: 2
    units: 256
  explorer:
    hidden: 128
    landmark_starts: 16
  achiever:
    td_layers: 2
    td_units: 256
    planner: gradient   # goals are reached by searching the model's imagination, not by the learned achiever
    plan_target: near_embed  # towards the goal's deter, then, once the frame looks like the goal image, its embedding
  route: {mode: graph, goal: replay, hop_patience: 15, finish: path}  # the way to the goal's node over a graph
                                    # of the replay, not the learned highway; the goal placed by place recognition
                                    # over the replay (its node and the achiever's deter target); a hop not made in
                                    # 15 steps is dropped and the route replanned; inside the goal's node, a path
                                    # over its replay states to the goal's
  strategy:
    unstick: 5          # exploring: after 5 still frames, a random action held for 10 steps
  train:
    seed_frames: 50000  # random actions, each held for 4 steps (paper 4,000 held for 1)
    seed_repeat: 4
    train_every: 5      # one update per 5 frames (paper 10)
    checkpoint_every: 10000
    fidelity_every: 5000  # frames between imagination-fidelity measurements (0: none)
    eval_every: 25000     # frames of acting between goal evaluations (RUN/eval_<frames>, evals.jsonl, curves.png)
    eval_trials: 1        # one trial per goal in drs train's evaluations (drs eval: the world's 3)
