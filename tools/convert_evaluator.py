#!/usr/bin/python3
"""Converts the official text-to-motion evaluator checkpoint into comand's
evaluator weights file (architecture.md §2, eval/torch/README.md).

usage: convert_evaluator.py CHECKPOINT OUT [--vocab DIR] [--meta DIR]

CHECKPOINT is the official layout (T2M checkpoints/t2m/text_mot_match/model/
finest.tar, evaluation.md §3): a torch-saved dict with the state dicts
`movement_encoder`, `text_encoder` and `motion_encoder`. Every size is
inferred from the tensor shapes. --vocab DIR adds the word table from the
official glove/our_vab_data.npy, our_vab_words.pkl and our_vab_idx.pkl
(evaluation.md §2.4); --meta DIR adds the evaluator normalisation from
mean.npy and std.npy (T2M checkpoints/t2m/Comp_v6_KLD01/meta/, or MDM's
t2m_mean.npy / t2m_std.npy).

OUT (HDF5):
  /movement_encoder/<key>, /text_encoder/<key>, /motion_encoder/<key>  f32
  /words/words [N] str, /words/vectors [N, Dw] f32      (with --vocab)
  /stats/mean, /stats/std [dim_pose] f32                (with --meta)
  attributes on "/": format, version, unit_length, max_text_len, source and
  the inferred sizes.

Run with /usr/bin/python3 (python3-torch, numpy, h5py). Exit status 1 with a
one-line message naming the file and the problem on bad input.
"""

import argparse
import os
import pickle
import sys

import numpy as np

NETWORKS = ("movement_encoder", "text_encoder", "motion_encoder")
GRU = [f"gru.{k}_l0{s}" for s in ("", "_reverse")
       for k in ("weight_ih", "weight_hh", "bias_ih", "bias_hh")]
HEAD = ["output_net.0.weight", "output_net.0.bias", "output_net.1.weight",
        "output_net.1.bias", "output_net.3.weight", "output_net.3.bias"]
KEYS = {
    "movement_encoder": ["main.0.weight", "main.0.bias", "main.3.weight",
                         "main.3.bias", "out_net.weight", "out_net.bias"],
    "text_encoder": ["hidden", "pos_emb.weight", "pos_emb.bias",
                     "input_emb.weight", "input_emb.bias"] + GRU + HEAD,
    "motion_encoder": ["hidden", "input_emb.weight", "input_emb.bias"] + GRU
    + HEAD,
}


class ConvertError(Exception):
    pass


def fail(source, problem):
    raise ConvertError(f"{source}: {problem}")


def shape(sd, net, key):
    return tuple(sd[net][key].shape)


def expect(source, net, key, got, want):
    if tuple(got) != tuple(want):
        fail(source, f"{net}.{key}: expected shape {list(want)}, got {list(got)}")


def infer_sizes(src, sd):
    """Every size from the shapes; checks each tensor's shape against them."""
    m0 = shape(sd, "movement_encoder", "main.0.weight")
    if len(m0) != 3 or m0[2] != 4:
        fail(src, f"movement_encoder.main.0.weight: expected [H, D, 4], got {list(m0)}")
    mh, din = m0[0], m0[1]
    ml = shape(sd, "movement_encoder", "main.3.weight")[0]
    h = shape(sd, "motion_encoder", "input_emb.weight")[0]
    e = shape(sd, "motion_encoder", "output_net.3.weight")[0]
    dw = shape(sd, "text_encoder", "pos_emb.weight")[0]
    ht = shape(sd, "text_encoder", "input_emb.weight")[0]
    want = {
        "movement_encoder": {
            "main.0.bias": (mh,), "main.3.weight": (ml, mh, 4),
            "main.3.bias": (ml,), "out_net.weight": (ml, ml),
            "out_net.bias": (ml,)},
        "text_encoder": {"pos_emb.weight": (dw, 15), "pos_emb.bias": (dw,),
                         "input_emb.weight": (ht, dw), "input_emb.bias": (ht,)},
        "motion_encoder": {"input_emb.weight": (h, ml), "input_emb.bias": (h,)},
    }
    for net, hid, inp in (("text_encoder", ht, ht), ("motion_encoder", h, h)):
        w = want[net]
        w["hidden"] = (2, 1, hid)
        for s in ("", "_reverse"):
            w[f"gru.weight_ih_l0{s}"] = (3 * hid, inp)
            w[f"gru.weight_hh_l0{s}"] = (3 * hid, hid)
            w[f"gru.bias_ih_l0{s}"] = (3 * hid,)
            w[f"gru.bias_hh_l0{s}"] = (3 * hid,)
        w.update({"output_net.0.weight": (hid, 2 * hid),
                  "output_net.0.bias": (hid,), "output_net.1.weight": (hid,),
                  "output_net.1.bias": (hid,), "output_net.3.weight": (e, hid),
                  "output_net.3.bias": (e,)})
    for net, keys in want.items():
        for key, s in keys.items():
            expect(src, net, key, shape(sd, net, key), s)
    return {"dim_pose": din + 4, "movement_hidden": mh, "movement_latent": ml,
            "motion_hidden": h, "text_hidden": ht, "dim_word": dw,
            "embedding_size": e}


def read_checkpoint(path):
    import torch
    if not os.path.isfile(path):
        fail(path, "no such file")
    try:
        ckpt = torch.load(path, map_location="cpu")
    except Exception as exc:  # noqa: BLE001 - any unreadable file
        fail(path, f"not a torch checkpoint ({type(exc).__name__}: {exc})")
    if not isinstance(ckpt, dict):
        fail(path, f"expected a dict with {', '.join(NETWORKS)}, got {type(ckpt).__name__}")
    sd = {}
    for net in NETWORKS:
        if net not in ckpt:
            fail(path, f"missing key '{net}' (expected the official finest.tar "
                       f"layout: {', '.join(NETWORKS)})")
        d = ckpt[net]
        if not isinstance(d, dict):
            fail(path, f"{net}: expected a state dict, got {type(d).__name__}")
        missing = [k for k in KEYS[net] if k not in d]
        if missing:
            fail(path, f"{net}: missing tensor '{missing[0]}'"
                       + (f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""))
        extra = [k for k in d if k not in KEYS[net]]
        if extra:
            fail(path, f"{net}: unexpected tensor '{extra[0]}'")
        sd[net] = {k: d[k].detach().cpu().float().numpy() for k in KEYS[net]}
    return sd


def read_vocab(d, dim_word):
    paths = [os.path.join(d, n) for n in
             ("our_vab_data.npy", "our_vab_words.pkl", "our_vab_idx.pkl")]
    for p in paths:
        if not os.path.isfile(p):
            fail(p, "no such file (--vocab needs our_vab_data.npy, "
                    "our_vab_words.pkl and our_vab_idx.pkl)")
    data = np.load(paths[0])
    with open(paths[1], "rb") as f:
        words = pickle.load(f)
    with open(paths[2], "rb") as f:
        idx = pickle.load(f)
    if data.ndim != 2 or data.shape[1] != dim_word:
        fail(paths[0], f"expected [N, {dim_word}] (the checkpoint's word "
                       f"dimension), got {list(data.shape)}")
    rows = sorted(idx.items(), key=lambda kv: kv[1])
    for w, i in rows:
        if not 0 <= i < data.shape[0]:
            fail(paths[2], f"word '{w}' has index {i} outside [0, {data.shape[0]})")
    for w in ("sos", "eos", "unk"):
        if w not in idx:
            fail(paths[2], f"no '{w}' word")
    if len(set(words)) != len(idx) or any(w not in idx for w in words):
        fail(paths[1], "the word list does not match our_vab_idx.pkl")
    names = [w for w, _ in rows]
    vectors = np.stack([data[i] for _, i in rows]).astype(np.float32)
    return names, vectors


def read_meta(d, dim_pose):
    out = []
    for names in (("mean.npy", "t2m_mean.npy"), ("std.npy", "t2m_std.npy")):
        paths = [os.path.join(d, n) for n in names]
        found = [p for p in paths if os.path.isfile(p)]
        if not found:
            fail(paths[0], "no such file (--meta needs mean.npy and std.npy)")
        a = np.load(found[0])
        if a.shape != (dim_pose,):
            fail(found[0], f"expected [{dim_pose}], got {list(a.shape)}")
        out.append(a.astype(np.float32))
    return out


def write(out, sd, sizes, source, vocab, meta):
    import h5py
    tmp = f"{out}.tmp{os.getpid()}"
    try:
        with h5py.File(tmp, "w", track_order=False) as f:
            for net in NETWORKS:
                g = f.create_group(net, track_order=False)
                for key in KEYS[net]:
                    g.create_dataset(key, data=sd[net][key], track_times=False)
            if vocab is not None:
                g = f.create_group("words")
                g.create_dataset("words", data=np.array(vocab[0], dtype=object),
                                 dtype=h5py.string_dtype("utf-8"), track_times=False)
                g.create_dataset("vectors", data=vocab[1], track_times=False)
            if meta is not None:
                g = f.create_group("stats")
                g.create_dataset("mean", data=meta[0], track_times=False)
                g.create_dataset("std", data=meta[1], track_times=False)
            attrs = {"format": "comand-evaluator-weights", "version": "1",
                     "unit_length": "4", "max_text_len": "20",
                     "source": source}
            attrs.update({k: str(v) for k, v in sizes.items()})
            for k, v in attrs.items():
                f.attrs[k] = v
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("checkpoint")
    p.add_argument("out")
    p.add_argument("--vocab", metavar="DIR",
                   help="folder with our_vab_data.npy, our_vab_words.pkl, our_vab_idx.pkl")
    p.add_argument("--meta", metavar="DIR",
                   help="folder with the evaluator's mean.npy and std.npy")
    a = p.parse_args(argv)
    try:
        sd = read_checkpoint(a.checkpoint)
        sizes = infer_sizes(a.checkpoint, sd)
        vocab = read_vocab(a.vocab, sizes["dim_word"]) if a.vocab else None
        meta = read_meta(a.meta, sizes["dim_pose"]) if a.meta else None
        write(a.out, sd, sizes, os.path.basename(a.checkpoint), vocab, meta)
    except ConvertError as exc:
        print(f"convert_evaluator.py: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {a.out}: " + ", ".join(f"{k} {v}" for k, v in sizes.items())
          + (f", {len(vocab[0])} words" if vocab else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
