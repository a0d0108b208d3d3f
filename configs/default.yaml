# `make run`: the built-in synthetic motions at small model sizes, sized for
# 2 CPU cores (models.md §7: the training stages take <= 10 min together).
# Sections appear as their stages land; every key is checked (a typo is an
# error naming the line).
device: cpu      # cpu | cuda | cuda:N (needs a CUDA libtorch)
threads: 0       # 0 = all cores (libtorch, OpenMP loops and BLAS)
seed: 1

ingest:
  source: synthetic
  mirror: true            # mirrored copies share their original's split
  min_frames: 40          # feature frames (HumanML3D loaders: 40 <= T' < 200)
  max_frames: 199
  split_fractions: [0.8, 0.1, 0.1]
  synthetic:
    num_motions: 480      # 40 clips per action, 12 actions
    min_seconds: 2.0
    max_seconds: 10.0

windows:
  train_stride: 5         # frames between training-window centres (1 in the paper; 5 on CPU)

pae:                      # Periodic Autoencoder (models.md §1, §7 "small")
  input: position_velocity  # positions + joint velocities (133-d): best of the ablation (docs/results.md); the paper: position
  hidden_channels: 44     # D / 3 (the paper, with position: 22)
  latent_channels: 8      # latent [A, F, B] is 24-d
  window_length: 41       # 2 s at 20 fps + 1
  batch_size: 32
  steps: 3000             # fixed budget on CPU (the paper: 10 epochs)
  lr: 1.0e-3              # cosine to lr_min
  lr_min: 1.0e-7
  weight_decay: 1.0e-4

clusters:                 # k-means on [A, F, B] (models.md §6), the paper's K
  k: 30
  n_init: 10
  features: afb           # [A, F, B] (with pae.input position_velocity the best of the ablation, docs/results.md)
                          # afb | afb_speed | afb_phase | pca_raw | mean_std | mean_std_pca
  frequency: raw          # raw | log: how F enters (the paper: raw)
  fit: all                # all | train: the windows k-means is fitted on (the paper: all)
  score: test             # figures on the test-split motions (the PAE never trained on them)
  outliers: sigma         # windows > 3 std from their centroid are left out of the label figures (the paper: by hand)
  outlier_sigma: 3.0
  subset: auto            # all for BVH and synthetic; paper_2to4s for HumanML3D
  ablation: true
  perplexity: 30
  tsne_iterations: 1000

l2m:                      # Latent-to-Motion (models.md §3, §7 "small"): 1,412,035 parameters
  model_dim: 128
  ff_dim: 256
  num_layers: 3
  num_heads: 4
  dropout: 0.1
  max_frames: 120           # longer training clips are cropped (J = 6)
  batch_size: 16
  steps: 250
  lr: 5.0e-4               # AdamW, constant (weight decay 0.01)

t2l:                      # Text-to-Latent (models.md §4, §7 "small"): 1,410,712 parameters
  text_features: word_vectors   # word_vectors | hashed_bag (tests without the table)
  model_dim: 128
  ff_dim: 256
  num_layers: 3
  num_heads: 4
  dropout: 0.1
  batch_size: 32
  steps: 500
  lr: 5.0e-4

evaluator:                # small (models.md §7), trained (evaluation.md §11.3)
  text_hidden: 256
  motion_hidden: 256
  movement_hidden: 256
  embedding_size: 128
  batch_size: 32
  steps: 250
  lr: 1.0e-3
  margin: 10.0

evaluate:                 # Table 3 protocol (evaluation.md §5, small data §11.2)
  replications: 20
  crops_per_item: 4
