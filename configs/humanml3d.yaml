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
