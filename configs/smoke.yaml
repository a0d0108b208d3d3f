# CI end-to-end run (`make test`): tiny sizes, the whole run <= 3 min on
# 2 cores. Metric gates are added as the evaluation lands.
device: cpu
threads: 0
seed: 7

ingest:
  source: synthetic
  mirror: false
  synthetic:
    num_motions: 96       # 8 clips per action
    min_seconds: 2.0
    max_seconds: 6.0

windows:
  train_stride: 5         # frames between training-window centres (1 in the paper; 5 on CPU)

pae:                      # tiny (models.md §7 "smoke"): 47,163 parameters
  hidden_channels: 8
  latent_channels: 4
  window_length: 41
  batch_size: 32
  steps: 300
  lr: 1.0e-3

clusters:                 # k-means on [A, F, B] (models.md §6)
  k: 12                   # 12 synthetic actions
  n_init: 4
  tsne_iterations: 400
