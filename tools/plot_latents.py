#!/usr/bin/env python3
"""Plot the PAE latents of a run: A, F and B of a few latent channels over
time (one latent per second) for chosen motions, as one PNG.

Usage (Debian's interpreter, with python3-h5py and python3-matplotlib):
  /usr/bin/python3 tools/plot_latents.py RUN_DIR OUT.png [--motion NAME_OR_LABEL]... [--channels N]

RUN_DIR is a work directory with ingest/motions.h5 and latents/latents.h5
(e.g. runs/bandai). A --motion value is a motion name, or a content label
whose first training motion with the most latents is taken.
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def strings(ds):
    return [s.decode() if isinstance(s, bytes) else s for s in ds[()]]


def pick(store, key):
    names = strings(store["/motions/name"])
    if key in names:
        return names.index(key)
    labels = strings(store["/labels/content"])
    if key not in labels:
        sys.exit(f"plot_latents: no motion or content label '{key}' (labels: {', '.join(labels)})")
    content = store["/motions/content"][()]
    mirrored = store["/motions/mirrored"][()]
    offset = store["/motions/frame_offset"][()]
    lengths = offset[1:] - offset[:-1]
    candidates = [i for i in range(len(names)) if content[i] == labels.index(key) and not mirrored[i]]
    return max(candidates, key=lambda i: (lengths[i], -i))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--motion", action="append", default=None)
    ap.add_argument("--channels", type=int, default=4)
    a = ap.parse_args()
    store = h5py.File(f"{a.run}/ingest/motions.h5", "r")
    lat = h5py.File(f"{a.run}/latents/latents.h5", "r")
    afb = lat["/afb"][()]
    offset = lat["/motion_offset"][()]
    c = afb.shape[1] // 3
    channels = list(range(min(a.channels, c)))
    motions = a.motion or ["walk", "kick"]
    names = strings(store["/motions/name"])
    fig, axes = plt.subplots(3, len(motions), figsize=(5.5 * len(motions), 7.5), squeeze=False, sharex="col")
    for col, key in enumerate(motions):
        m = pick(store, key)
        rows = afb[offset[m]:offset[m + 1]]
        t = np.arange(len(rows)) + 0.5  # latent j is centred on second j + 0.5
        for r, (what, unit) in enumerate([("A (amplitude)", ""), ("F (frequency)", " Hz"), ("B (offset)", "")]):
            ax = axes[r][col]
            for ch in channels:
                ax.plot(t, rows[:, r * c + ch], marker="o", ms=3, label=f"channel {ch}")
            ax.set_ylabel(what + unit)
            ax.grid(alpha=0.3)
            if r == 0:
                ax.set_title(f"{key}: {names[m]} ({len(rows)} s)", fontsize=9)
        axes[2][col].set_xlabel("time (s)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"PAE latents of {a.run}", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print(f"plot_latents: wrote {a.out}")


if __name__ == "__main__":
    main()
