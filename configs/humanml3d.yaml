# The paper's settings on a HumanML3D folder (GPU-sized models). Set the
# folder with --set ingest.root=/path/to/HumanML3D.
device: cpu
threads: 0
seed: 1

ingest:
  source: humanml3d
  root: ../HumanML3D
  mirror: true            # keep the M-clips listed in the split files
  min_frames: 40          # the loaders' 40 <= T' < 200
  max_frames: 199

windows:
  train_stride: 1         # one training window per frame, as the reference

pae:                      # the paper / reference sizes (models.md §1.3, §7)
  hidden_channels: 22
  latent_channels: 8
  window_length: 41
  batch_size: 32
  epochs: 10
  lr: 1.0e-4
  lr_min: 1.0e-7
  weight_decay: 1.0e-4

clusters:                 # the paper: K = 30 on the 2-4 s clips
  k: 30
  n_init: 10
  features: afb
  subset: paper_2to4s

l2m:                      # Latent-to-Motion (models.md §3, §7 "paper"): 15,839,299 parameters
  model_dim: 256
  ff_dim: 1024
  num_layers: 6
  num_heads: 4
  dropout: 0.1
  max_frames: 196           # longer training clips are cropped (J = 10)
  batch_size: 32
  epochs: 300
  lr: 1.0e-4               # AdamW, constant (weight decay 0.01)

t2l:                      # Text-to-Latent (models.md §4, §7 "paper"): 15,836,696 parameters
  text_features: word_vectors   # word_vectors | hashed_bag (tests without the table)
  model_dim: 256
  ff_dim: 1024
  num_layers: 6
  num_heads: 4
  dropout: 0.1
  batch_size: 32
  epochs: 300
  lr: 1.0e-4

evaluator:                # the paper's evaluator (models.md §7, evaluation.md §3)
  # The usual setting: the official weights converted with
  # `tools/convert_evaluator.py finest.tar evaluator.h5 --vocab glove --meta meta`
  # (every size then comes from the file):
  # weights: evaluator.h5
  # Without them the stage retrains at the official sizes (100-d word vectors):
  text_hidden: 512
  motion_hidden: 1024
  movement_hidden: 512
  embedding_size: 512
  batch_size: 8           # the official README
  epochs: 300
  lr: 1.0e-4
  margin: 10.0

evaluate:                 # Table 3 protocol (evaluation.md §5, small data §11.2)
  replications: 20
  crops_per_item: 1       # the official protocol
