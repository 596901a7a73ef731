# The paper's sizes (DreamerV2 world model as in Dr. Strategy's official code; reference.md):
# every field as in defaults.yaml. Meant for a GPU or a patient user: about 40 s per world-model
# update and 238 s per update of the whole agent on 2 CPU cores (bench/README.md).
{}
