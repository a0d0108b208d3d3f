# CI end-to-end run (`make test`): tiny sizes, the whole run <= 3 min on
# 2 cores. Metric gates are added as the evaluation lands.
device: cpu
threads: 0
seed: 7

ingest:
  source: synthetic
  mirror: false
  synthetic:
    num_motions: 160      # 13-14 clips per action; ~16 test clips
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

l2m:                      # Latent-to-Motion (models.md §3, §7 "smoke"): 244,035 parameters
  model_dim: 64
  ff_dim: 128
  num_layers: 2
  num_heads: 4
  dropout: 0.1
  max_frames: 60           # longer training clips are cropped (J = 3)
  batch_size: 16
  steps: 200
  lr: 1.0e-3               # AdamW, constant (weight decay 0.01)

t2l:                      # Text-to-Latent (models.md §4, §7 "smoke"): 242,572 parameters
  text_features: word_vectors   # word_vectors | hashed_bag (tests without the table)
  model_dim: 64
  ff_dim: 128
  num_layers: 2
  num_heads: 4
  dropout: 0.1
  batch_size: 16
  steps: 300
  lr: 1.0e-3

evaluator:                # tiny (models.md §7 "smoke"), trained (evaluation.md §11.3)
  text_hidden: 64
  motion_hidden: 64
  movement_hidden: 64
  embedding_size: 32
  batch_size: 32
  steps: 300
  lr: 1.0e-3
  margin: 10.0

evaluate:                 # Table 3 protocol (evaluation.md §5, small data §11.2)
  replications: 20
  crops_per_item: 8       # 16 test clips x 8 crops: N = 128, pool 12
  classifier_steps: 300   # multi-action scoring's GRU (evaluate/multiaction.json)
  classifier_hidden: 64

report:
  gates: configs/gates/smoke.yaml   # make test fails when a metric regresses

generate:                 # the generation cache (evaluation.md §11.1)
  match_exact: true       # brute force: exact and as fast as FLANN at this size
  match_k: 5              # stochastic matching for multimodality
  mm_num_repeats: 30

ik:
  method: analytic        # the Ceres fit is tested on its own (tests/ik); CI time
