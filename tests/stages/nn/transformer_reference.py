#!/usr/bin/env python3
"""Writes the PyTorch reference outputs of the shared transformer blocks
(models.md §2) for tests/stages/nn/transformer_blocks_test.cc.

usage: transformer_reference.py PAE_REFERENCE_PY OUT_FILE

The blocks are FirstTokenEncoder and TimeQueryDecoder of the shared
bench/pae_reference.py. Their weights are randomised (LayerNorms included),
they run in eval mode, and the file holds every parameter, the inputs and
the outputs as named float32 tensors:
  u32 count, then per tensor: u32 name length, name (UTF-8), u32 ndim,
  i64 dims[ndim], f32 data (C order); little endian.
"""
import importlib.util
import struct
import sys

import torch


def main():
    spec = importlib.util.spec_from_file_location("pae_reference", sys.argv[1])
    ref = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ref)
    torch.manual_seed(0)
    torch.set_num_threads(1)
    d, layers, heads, ff = 32, 2, 4, 64
    enc = ref.FirstTokenEncoder(12, d, layers, heads, ff, 0.1)
    dec = ref.TimeQueryDecoder(67, d, layers, heads, ff, 0.1)
    with torch.no_grad():
        for p in list(enc.parameters()) + list(dec.parameters()):
            p.add_(0.1 * torch.randn_like(p))
    enc.eval()
    dec.eval()
    x = torch.randn(3, 5, 12)
    x_valid = torch.tensor([[1, 1, 1, 1, 1], [1, 1, 1, 0, 0], [1, 0, 0, 0, 0]],
                           dtype=torch.bool)
    y_valid = torch.zeros(3, 7, dtype=torch.bool)
    for b, n in enumerate([7, 4, 2]):
        y_valid[b, :n] = True
    with torch.no_grad():
        z = enc(x, x_valid)
        y = dec(z, y_valid)
    tensors = {}
    for name, t in enc.state_dict().items():
        if name != "pe":
            tensors["enc." + name] = t
    for name, t in dec.state_dict().items():
        if name != "pe":
            tensors["dec." + name] = t
    tensors.update({"x": x, "x_valid": x_valid, "y_valid": y_valid,
                    "enc_out": z, "dec_out": y,
                    "pe_table": ref.sinusoid_table(64, d)[:, 0, :]})
    with open(sys.argv[2], "wb") as f:
        f.write(struct.pack("<I", len(tensors)))
        for name, t in tensors.items():
            t = t.detach().float().contiguous()
            raw = name.encode()
            f.write(struct.pack("<I", len(raw)))
            f.write(raw)
            f.write(struct.pack("<I", t.dim()))
            f.write(struct.pack("<%dq" % t.dim(), *t.shape))
            f.write(t.numpy().astype("<f4").tobytes())


if __name__ == "__main__":
    main()
