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
