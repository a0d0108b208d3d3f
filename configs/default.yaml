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
  hidden_channels: 22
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
  features: afb           # afb | afb_phase | pca_raw | mean_std
  subset: auto            # all for BVH and synthetic; paper_2to4s for HumanML3D
  ablation: true
  perplexity: 30
  tsne_iterations: 1000
