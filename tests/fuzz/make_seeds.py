#!/usr/bin/python3
"""Writes the seed corpora of the fuzz targets (scripts/fuzz.sh, `make fuzz`).

usage: make_seeds.py OUT_DIR SHARED_DIR REPO_DIR

OUT_DIR/<target>/ gets small valid (and a few nearly valid) inputs: real
files from SHARED_DIR/data (HumanML3D sample .npy, Bandai BVH and
captions.tsv) cut down to fit the target's -max_len, the configs of
REPO_DIR/configs, and hand-made ones. Only the standard library is used.
"""

import gzip
import os
import struct
import sys


def write(out, target, name, data):
    folder = os.path.join(out, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def npy(descr, shape, payload, fortran=False, version=1):
    """A .npy file as numpy.save writes it (versions 1, 2 and 3)."""
    shape_text = "(" + "".join("%d, " % d for d in shape).rstrip(" ")
    shape_text = shape_text.rstrip(",") + ("," if len(shape) == 1 else "") + ")"
    header = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (
        descr, "True" if fortran else "False", shape_text)
    size_bytes = 2 if version == 1 else 4
    total = 6 + 2 + size_bytes + len(header) + 1
    header += " " * ((64 - total % 64) % 64) + "\n"
    length = struct.pack("<H" if version == 1 else "<I", len(header))
    return b"\x93NUMPY" + bytes([version, 0]) + length + header.encode() + payload


def npy_seeds(out, shared):
    sample = os.path.join(shared, "data", "humanml3d-sample")
    for name in ["Mean.npy", "Std.npy", "golden/target_skeleton_offsets.npy"]:
        path = os.path.join(sample, name)
        if os.path.exists(path):
            with open(path, "rb") as f:
                write(out, "npy", os.path.basename(name), f.read())
    six = struct.pack("<6f", 0, 1, 2, 3, 4, 5)
    write(out, "npy", "f4.npy", npy("<f4", [2, 3], six))
    write(out, "npy", "f4_fortran.npy", npy("<f4", [2, 3], six, fortran=True))
    write(out, "npy", "f4_big.npy", npy(">f4", [2, 3], struct.pack(">6f", *range(6))))
    write(out, "npy", "f8_v2.npy", npy("<f8", [3], struct.pack("<3d", 1, 2, 3), version=2))
    write(out, "npy", "i8_v3.npy", npy("<i8", [2], struct.pack("<2q", -1, 7), version=3))
    write(out, "npy", "i4.npy", npy("<i4", [1, 2, 1], struct.pack("<2i", 5, 6)))
    write(out, "npy", "i2.npy", npy("<i2", [2], struct.pack("<2h", 5, 6)))
    write(out, "npy", "u2.npy", npy(">u2", [2], struct.pack(">2H", 5, 6)))
    write(out, "npy", "u1.npy", npy("|u1", [3], b"\x01\x02\x03"))
    write(out, "npy", "i1.npy", npy("|i1", [3], b"\xff\x02\x03"))
    write(out, "npy", "b1.npy", npy("|b1", [3], b"\x00\x01\x02"))
    write(out, "npy", "bool.npy", npy("?", [2], b"\x00\x01"))
    write(out, "npy", "scalar.npy", npy("<f4", [], struct.pack("<f", 1.5)))
    write(out, "npy", "empty.npy", npy("<f4", [0, 263], b""))
    write(out, "npy", "nan.npy", npy("<f4", [2], struct.pack("<2f", float("nan"), 1)))
    write(out, "npy", "object.npy", npy("|O", [1], b"\x00" * 8))


def bvh_text(shared, name, frames):
    """The hierarchy of a Bandai clip with its first `frames` frames."""
    with gzip.open(os.path.join(shared, "data", "bandai", name), "rt") as f:
        lines = f.read().splitlines()
    motion = lines.index("MOTION")
    head = lines[:motion + 1] + ["Frames:\t%d" % frames, lines[motion + 2]]
    return "\n".join(head + lines[motion + 3:motion + 3 + frames]) + "\n"


TINY_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
1 90 0 10 -5 +2.5e1 0 0 0
"""


def bvh_seeds(out, shared):
    clips = ["dataset-1/data/dataset-1_bow_active_001.bvh.gz",
             "dataset-2/data/dataset-2_raise-up-both-hands_active_005.bvh.gz"]
    texts = {"tiny.bvh": TINY_BVH,
             "tiny_crlf.bvh": TINY_BVH.replace("\n", "\r\n"),
             "tiny_bom.bvh": "\ufeff" + TINY_BVH}
    for i, clip in enumerate(clips):
        if os.path.exists(os.path.join(shared, "data", "bandai", clip)):
            texts["bandai%d.bvh" % (i + 1)] = bvh_text(shared, clip, 3)
    for name, text in texts.items():
        write(out, "bvh", name, text)
        write(out, "bvh_gzip", name + ".gz", gzip.compress(text.encode(), mtime=0))


CAPTION_LINES = [
    "a man kicks something or someone with his left leg.#a/DET man/NOUN "
    "kick/VERB something/PRON or/CCONJ someone/PRON with/ADP his/DET left/ADJ "
    "leg/NOUN#0.0#0.0",
    "a person walks forward then turns left.#a/DET person/NOUN walk/VERB "
    "forward/ADV then/ADV turn/VERB left/ADV#1.5#4.25",
    "someone waves the right hand clockwise#someone/PRON wave/VERB the/DET "
    "right/ADJ hand/NOUN clockwise/ADV#nan#nan",
    "Left-handed throw.##0.0#0.0",
]


def caption_seeds(out, shared):
    write(out, "captions", "humanml3d.txt", "\n".join(CAPTION_LINES) + "\n")
    write(out, "captions", "crlf.txt", "\r\n".join(CAPTION_LINES[:2]) + "\r\n")
    write(out, "captions", "one.txt", CAPTION_LINES[2])
    tsv = os.path.join(shared, "data", "bandai", "captions.tsv")
    if os.path.exists(tsv):
        with open(tsv) as f:
            rows = f.read().splitlines()
        write(out, "captions_tsv", "bandai.tsv", "\n".join(rows[:4]) + "\n")
    header = "path\tcontent\tstyle\tverb\tcaption_1\tcaption_2\tcaption_3\t"
    header += "tokens_1\ttokens_2\ttokens_3"
    row = "a.bvh\twave\tnormal\twave\ta man waves\the waves left\twaving\t"
    row += "a/DET man/NOUN wave/VERB\the/PRON wave/VERB left/ADV\twave/VERB"
    write(out, "captions_tsv", "small.tsv", header + "\n" + row + "\n")


def config_seeds(out, repo):
    configs = os.path.join(repo, "configs")
    for name in sorted(os.listdir(configs)):
        if name.endswith(".yaml"):
            with open(os.path.join(configs, name), "rb") as f:
                write(out, "config", name, f.read())
    write(out, "config", "sets.yaml",
          b"seed: 3\nclusters:\n  k: 4\n\0clusters.k=5\0threads=1")
    write(out, "config", "empty.yaml", b"{}\n")


def timeline_seeds(out):
    names = "\nkick\nwalk\nwalk-2\nwave right hand\n"
    specs = ["kick@0-2,walk@2-4.5", "cluster:1@0-1.5,blank@2-3",
             '"a man \\"jumps\\", twice"@0-2,wave right hand@3-5',
             "walk-2@0.49-2.5,kick@10-11"]
    for i, spec in enumerate(specs):
        write(out, "timeline", "spec%d" % i, spec + names)


def vlen(texts):
    """hdf5_fuzz_file.h: the elements of a variable-length string object."""
    data = b""
    for t in texts:
        data += bytes([len(t)]) + t.encode()
    return data


def hdf5_seeds(out):
    # dataset: op 0, name, type (7 = vlen string + cset byte), rank, dims.
    words = bytes([0, 0, 7, 1, 1, 3]) + vlen(["unk", "the", "man"])
    vectors = bytes([0, 1, 0, 2, 3, 2]) + struct.pack("<6f", 0, 0, 1, 2, 3, 4)
    # attribute: op 1, name, key, on "/", type 7 + cset, count 0 (scalar).
    source = bytes([1, 0, 0, 1, 7, 1, 0]) + vlen(["wink"])
    write(out, "word_vectors", "table", words + vectors + source)
    write(out, "word_vectors", "no_unk", bytes([0, 0, 7, 1, 1, 1]) + vlen(["a"]))
    # The weights-file names of fuzz_hdf5_reader.cc: 0 main.0.weight,
    # 4 /stats/mean, 6 /words/words, 7 /words/vectors; key 0 format.
    weight = bytes([0, 0, 0, 2, 2, 3]) + struct.pack("<6f", *range(6))
    mean = bytes([0, 4, 1, 1, 3]) + struct.pack("<3d", 1, 2, 3)
    table = bytes([0, 6, 7, 0, 1, 3]) + vlen(["sos", "eos", "unk"])
    table += bytes([0, 7, 0, 2, 3, 1]) + struct.pack("<3f", 1, 2, 3)
    fmt = bytes([1, 0, 0, 1, 8, 7, 0, 0]) + b"comand-e"
    write(out, "hdf5_reader", "weights", weight + mean + table + fmt)
    write(out, "hdf5_reader", "attribute_array",
          bytes([1, 0, 4, 1, 7, 1, 3]) + vlen(["a", "bc", "d"]))


def json_seeds(out):
    doc = ('{"precision":8,"l2NormIndex":3,"wordIndex":4,"size":2,'
           '"dimensions":3,"words":["unk","the"],'
           '"vectors":{"unk":[0,0,0,0,0],"the":[0.1,-2e-3,3,3.0,1]},'
           '"unkVector":[0,0,0,0,-1]}')
    write(out, "word_vectors_json", "package", b"\x03" + doc.encode())
    write(out, "word_vectors_json", "escapes",
          b"\x00" + '{"dimensions":1,"vectors":{"unk":[1,1,0],'
          '"\\u00e9\\ud83d\\ude00":[2,2,1]}}'.encode())


def main():
    out, shared, repo = sys.argv[1:4]
    npy_seeds(out, shared)
    bvh_seeds(out, shared)
    caption_seeds(out, shared)
    config_seeds(out, repo)
    timeline_seeds(out)
    hdf5_seeds(out)
    json_seeds(out)


if __name__ == "__main__":
    main()
