#!/usr/bin/python3
"""Python reference of the evaluator networks (evaluation.md §3), for the
round-trip test and the benchmark of eval/torch.

The three classes are T2M's networks/modules.py MovementConvEncoder,
MotionEncoderBiGRUCo and TextEncoderBiGRUCo (same layers, same parameter
names), and `encode` follows networks/evaluator_wrapper.py: drop the four
foot-contact dims, movement encoder, m_lens // unit_length, packed GRUs on
rows sorted by length (here sorted and unsorted around each encoder, so the
outputs are in input order).

Run with /usr/bin/python3 (python3-torch, numpy):
  evaluator_reference.py checkpoint OUT.tar [--dim-word D] [--sizes official|small|tiny] [--seed S]
  evaluator_reference.py vocab DIR --dim-word D [--seed S]
  evaluator_reference.py inputs DIR [--n N] [--dim-word D] [--seed S]
  evaluator_reference.py embed CHECKPOINT DIR   (writes DIR/ref_motion.npy, DIR/ref_text.npy)
  evaluator_reference.py bench CHECKPOINT DIR [--repeat R] [--threads T]
"""

import argparse
import pickle
import sys
import time

import numpy as np
import torch
import torch.nn as nn
from torch.nn.utils.rnn import pack_padded_sequence


def init_weight(m):
    if isinstance(m, (nn.Conv1d, nn.Linear, nn.ConvTranspose1d)):
        nn.init.xavier_normal_(m.weight)
        if m.bias is not None:
            nn.init.constant_(m.bias, 0)


class MovementConvEncoder(nn.Module):
    def __init__(self, input_size, hidden_size, output_size):
        super().__init__()
        self.main = nn.Sequential(
            nn.Conv1d(input_size, hidden_size, 4, 2, 1),
            nn.Dropout(0.2, inplace=True),
            nn.LeakyReLU(0.2, inplace=True),
            nn.Conv1d(hidden_size, output_size, 4, 2, 1),
            nn.Dropout(0.2, inplace=True),
            nn.LeakyReLU(0.2, inplace=True),
        )
        self.out_net = nn.Linear(output_size, output_size)
        self.main.apply(init_weight)
        self.out_net.apply(init_weight)

    def forward(self, inputs):
        inputs = inputs.permute(0, 2, 1)
        outputs = self.main(inputs).permute(0, 2, 1)
        return self.out_net(outputs)


class MotionEncoderBiGRUCo(nn.Module):
    def __init__(self, input_size, hidden_size, output_size):
        super().__init__()
        self.input_emb = nn.Linear(input_size, hidden_size)
        self.gru = nn.GRU(hidden_size, hidden_size, batch_first=True,
                          bidirectional=True)
        self.output_net = nn.Sequential(
            nn.Linear(hidden_size * 2, hidden_size),
            nn.LayerNorm(hidden_size),
            nn.LeakyReLU(0.2, inplace=True),
            nn.Linear(hidden_size, output_size))
        self.input_emb.apply(init_weight)
        self.output_net.apply(init_weight)
        self.hidden_size = hidden_size
        self.hidden = nn.Parameter(torch.randn((2, 1, self.hidden_size),
                                               requires_grad=True))

    def forward(self, inputs, m_lens):
        num_samples = inputs.shape[0]
        input_embs = self.input_emb(inputs)
        hidden = self.hidden.repeat(1, num_samples, 1)
        cap_lens = m_lens.data.tolist()
        emb = pack_padded_sequence(input_embs, cap_lens, batch_first=True)
        gru_seq, gru_last = self.gru(emb, hidden)
        gru_last = torch.cat([gru_last[0], gru_last[1]], dim=-1)
        return self.output_net(gru_last)


class TextEncoderBiGRUCo(nn.Module):
    def __init__(self, word_size, pos_size, hidden_size, output_size):
        super().__init__()
        self.pos_emb = nn.Linear(pos_size, word_size)
        self.input_emb = nn.Linear(word_size, hidden_size)
        self.gru = nn.GRU(hidden_size, hidden_size, batch_first=True,
                          bidirectional=True)
        self.output_net = nn.Sequential(
            nn.Linear(hidden_size * 2, hidden_size),
            nn.LayerNorm(hidden_size),
            nn.LeakyReLU(0.2, inplace=True),
            nn.Linear(hidden_size, output_size))
        self.input_emb.apply(init_weight)
        self.pos_emb.apply(init_weight)
        self.output_net.apply(init_weight)
        self.hidden_size = hidden_size
        self.hidden = nn.Parameter(torch.randn((2, 1, self.hidden_size),
                                               requires_grad=True))

    def forward(self, word_embs, pos_onehot, cap_lens):
        num_samples = word_embs.shape[0]
        pos_embs = self.pos_emb(pos_onehot)
        inputs = word_embs + pos_embs
        input_embs = self.input_emb(inputs)
        hidden = self.hidden.repeat(1, num_samples, 1)
        cap_lens = cap_lens.data.tolist()
        emb = pack_padded_sequence(input_embs, cap_lens, batch_first=True)
        gru_seq, gru_last = self.gru(emb, hidden)
        gru_last = torch.cat([gru_last[0], gru_last[1]], dim=-1)
        return self.output_net(gru_last)


# (movement hidden, movement latent, motion hidden, text hidden, embedding)
SIZES = {
    "official": (512, 512, 1024, 512, 512),
    "small": (256, 256, 256, 256, 128),
    "tiny": (32, 24, 40, 48, 16),
}
DIM_POSE = 263
UNIT_LENGTH = 4


def build(dim_word, sizes):
    mh, ml, h, ht, e = SIZES[sizes]
    return (MovementConvEncoder(DIM_POSE - 4, mh, ml),
            TextEncoderBiGRUCo(dim_word, 15, ht, e),
            MotionEncoderBiGRUCo(ml, h, e))


def load(path):
    ckpt = torch.load(path, map_location="cpu")
    mov_sd, txt_sd, mot_sd = (ckpt["movement_encoder"], ckpt["text_encoder"],
                              ckpt["motion_encoder"])
    mh, din, _ = mov_sd["main.0.weight"].shape
    ml = mov_sd["main.3.weight"].shape[0]
    h = mot_sd["input_emb.weight"].shape[0]
    e = mot_sd["output_net.3.weight"].shape[0]
    dw = txt_sd["pos_emb.weight"].shape[0]
    ht = txt_sd["input_emb.weight"].shape[0]
    mov = MovementConvEncoder(din, mh, ml)
    txt = TextEncoderBiGRUCo(dw, 15, ht, e)
    mot = MotionEncoderBiGRUCo(ml, h, e)
    mov.load_state_dict(mov_sd)
    txt.load_state_dict(txt_sd)
    mot.load_state_dict(mot_sd)
    for m in (mov, txt, mot):
        m.eval()
    return mov, txt, mot


def encode_motion(mov, mot, motions, m_lens):
    """motions (B, T, 263) float32, m_lens (B,) frames -> (B, E), input order."""
    m_lens = torch.as_tensor(np.asarray(m_lens, dtype=np.int64))
    order = np.argsort(-m_lens.numpy(), kind="stable")
    inv = np.argsort(order)
    x = torch.as_tensor(motions)[order]
    movements = mov(x[..., :-4]).detach()
    lens = m_lens[order] // UNIT_LENGTH
    return mot(movements, lens)[inv]


def encode_text(txt, words, pos, cap_lens):
    cap_lens = torch.as_tensor(np.asarray(cap_lens, dtype=np.int64))
    order = np.argsort(-cap_lens.numpy(), kind="stable")
    inv = np.argsort(order)
    return txt(torch.as_tensor(words)[order], torch.as_tensor(pos)[order],
               cap_lens[order])[inv]


def cmd_checkpoint(a):
    torch.manual_seed(a.seed)
    mov, txt, mot = build(a.dim_word, a.sizes)
    # Random values everywhere (biases and LayerNorm too), so that every
    # tensor's conversion matters.
    with torch.no_grad():
        for m in (mov, txt, mot):
            for p in m.parameters():
                p.copy_(torch.randn_like(p) * (1.0 / max(1, p.shape[-1]) ** 0.5))
    torch.save({"movement_encoder": mov.state_dict(),
                "text_encoder": txt.state_dict(),
                "motion_encoder": mot.state_dict(),
                "opt_text_encoder": {}, "opt_motion_encoder": {},
                "epoch": 0, "iter": 0}, a.out)


def cmd_vocab(a):
    rng = np.random.default_rng(a.seed)
    words = ["sos", "eos", "unk", "a", "man", "kick", "walk", "forward"]
    data = rng.standard_normal((len(words), a.dim_word)).astype(np.float32)
    np.save(f"{a.out}/our_vab_data.npy", data)
    with open(f"{a.out}/our_vab_words.pkl", "wb") as f:
        pickle.dump(words, f)
    with open(f"{a.out}/our_vab_idx.pkl", "wb") as f:
        pickle.dump({w: i for i, w in enumerate(words)}, f)


def cmd_inputs(a):
    rng = np.random.default_rng(a.seed)
    n, t, l = a.n, 196, 22
    m_lens = rng.integers(4, t + 1, size=n).astype(np.int64)
    m_lens[0], m_lens[-1] = t, 4
    motions = rng.standard_normal((n, t, DIM_POSE)).astype(np.float32)
    for i, m in enumerate(m_lens):
        motions[i, m:] = 0
    words = rng.standard_normal((n, l, a.dim_word)).astype(np.float32)
    pos = np.zeros((n, l, 15), dtype=np.float32)
    pos[np.arange(n)[:, None], np.arange(l)[None, :],
        rng.integers(0, 15, size=(n, l))] = 1
    cap_lens = rng.integers(2, l + 1, size=n).astype(np.int32)
    cap_lens[0] = l
    np.save(f"{a.out}/motions.npy", motions)
    np.save(f"{a.out}/m_lens.npy", m_lens)
    np.save(f"{a.out}/words.npy", words)
    np.save(f"{a.out}/pos.npy", pos)
    np.save(f"{a.out}/cap_lens.npy", cap_lens)


def read_inputs(d):
    return (np.load(f"{d}/motions.npy"), np.load(f"{d}/m_lens.npy"),
            np.load(f"{d}/words.npy"), np.load(f"{d}/pos.npy"),
            np.load(f"{d}/cap_lens.npy"))


def cmd_embed(a):
    mov, txt, mot = load(a.checkpoint)
    motions, m_lens, words, pos, cap_lens = read_inputs(a.dir)
    with torch.no_grad():
        em = encode_motion(mov, mot, motions, m_lens)
        et = encode_text(txt, words, pos, cap_lens)
    np.save(f"{a.dir}/ref_motion.npy", em.numpy().astype(np.float32))
    np.save(f"{a.dir}/ref_text.npy", et.numpy().astype(np.float32))


def cmd_bench(a):
    torch.set_num_threads(a.threads)
    mov, txt, mot = load(a.checkpoint)
    motions, m_lens, words, pos, cap_lens = read_inputs(a.dir)
    with torch.no_grad():
        encode_motion(mov, mot, motions, m_lens)  # warm-up
        t0 = time.perf_counter()
        for _ in range(a.repeat):
            encode_motion(mov, mot, motions, m_lens)
        t1 = time.perf_counter()
        for _ in range(a.repeat):
            encode_text(txt, words, pos, cap_lens)
        t2 = time.perf_counter()
    n = motions.shape[0] * a.repeat
    print(f"motion {n / (t1 - t0):.3f}")
    print(f"text {n / (t2 - t1):.3f}")


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("checkpoint")
    c.add_argument("out")
    c.add_argument("--dim-word", type=int, default=300)
    c.add_argument("--sizes", choices=sorted(SIZES), default="official")
    c.add_argument("--seed", type=int, default=0)
    v = sub.add_parser("vocab")
    v.add_argument("out")
    v.add_argument("--dim-word", type=int, default=300)
    v.add_argument("--seed", type=int, default=0)
    i = sub.add_parser("inputs")
    i.add_argument("out")
    i.add_argument("--n", type=int, default=32)
    i.add_argument("--dim-word", type=int, default=300)
    i.add_argument("--seed", type=int, default=0)
    e = sub.add_parser("embed")
    e.add_argument("checkpoint")
    e.add_argument("dir")
    b = sub.add_parser("bench")
    b.add_argument("checkpoint")
    b.add_argument("dir")
    b.add_argument("--repeat", type=int, default=3)
    b.add_argument("--threads", type=int, default=1)
    a = p.parse_args()
    {"checkpoint": cmd_checkpoint, "vocab": cmd_vocab, "inputs": cmd_inputs,
     "embed": cmd_embed, "bench": cmd_bench}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
