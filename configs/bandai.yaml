# Real motion capture: the Bandai Namco Research Motion Dataset subset in
# ../shared/data/bandai (CC BY-NC 4.0; labels and template captions).
device: cpu
threads: 0
seed: 1

ingest:
  source: bvh
  root: ../shared/data/bandai
  mirror: true
  min_frames: 40          # 20 fps feature frames; shorter loops are skipped
  max_frames: 196         # longer clips are cut into segments of <= 196
  split_long: true
  bvh:
    mapping: bandai       # SKELETON.md §6 (spine2 = mid(Spine, Chest))
    scale: 0.01           # centimetres -> metres

windows:
  train_stride: 5         # frames between training-window centres (1 in the paper; 5 on CPU)

pae:                      # Periodic Autoencoder (models.md §1, §7 "small")
  input: position_velocity  # positions + joint velocities (133-d): best of the ablation (docs/results.md); the paper: position
  hidden_channels: 44     # D / 3 (the paper, with position: 22)
  latent_channels: 8
  window_length: 41
  batch_size: 32
  steps: 6000
  lr: 1.0e-3
  lr_min: 1.0e-7
  weight_decay: 1.0e-4

clusters:                 # k-means on [A, F, B] (models.md §6), the paper's K
  k: 30
  n_init: 10
  features: afb           # [A, F, B] (with pae.input position_velocity the best of the ablation, docs/results.md)
                          # afb | afb_speed | afb_phase | pca_raw | mean_std | mean_std_pca
  frequency: raw          # raw | log: how F enters (the paper: raw)
  fit: all                # all | train: the windows k-means is fitted on (the paper: all)
  score: test             # figures on the test-split clips (the PAE never trained on them)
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
  max_frames: 196           # longer training clips are cropped (J = 10)
  batch_size: 32
  steps: 700
  lr: 5.0e-4               # AdamW, constant (weight decay 0.01)

t2l:                      # Text-to-Latent (models.md §4, §7 "small"): 1,410,712 parameters
  text_features: word_vectors   # word_vectors | hashed_bag (tests without the table)
  model_dim: 128
  ff_dim: 256
  num_layers: 3
  num_heads: 4
  dropout: 0.1
  batch_size: 32
  steps: 2000
  lr: 5.0e-4

evaluator:                # small (models.md §7), trained (evaluation.md §11.3)
  text_hidden: 256
  motion_hidden: 256
  movement_hidden: 256
  embedding_size: 128
  batch_size: 32
  steps: 800
  lr: 1.0e-3
  margin: 10.0

evaluate:                 # Table 3 protocol (evaluation.md §5, small data §11.2)
  replications: 20
  crops_per_item: 4       # ~88 test clips x 4 crops: N = 352, pool 32 (§11.2)
