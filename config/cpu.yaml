# The default: sized so that the whole agent can learn on a 2-core laptop without a GPU.
# See bench/README.md for the measurements behind these numbers. Differences from paper.yaml:
#   32x32 frames (paper 64x64), 3 encoder convs of depth 16 (paper 4 of depth 48), a decoder
#   of 3 sub-pixel layers of depth 16, batch 8 x 32 (paper 50 x 50). RSSM sizes as the paper.
world_model:
  image_size: 32
  encoder: {depth: 16, kernels: [4, 4, 4]}  # 32 -> 15 -> 6 -> 2: embed 2x2x64 = 256
  decoder: {depth: 16, kernels: [5, 6, 6], kind: subpixel}  # 1 -> 5 -> 14 -> 32
  rssm: {stoch: 16, classes: 16}  # paper 32 x 32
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
  train:
    checkpoint_every: 10000
    fidelity_every: 5000  # frames between imagination-fidelity measurements (0: none)
    eval_every: 20000     # frames between goal evaluations (RUN/eval_<frames>, evals.jsonl, curves.png)
