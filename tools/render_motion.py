#!/usr/bin/python3
"""Stick-figure strip of a motion: N evenly spaced frames as PNG.

Reads a .npy of joint positions, (T, 22, 3) or (T, 66), metres, Y up
(HumanML3D joint order), and draws the 22-joint skeleton as lines along the
HumanML3D parents: left limbs red, right limbs blue, spine and head black,
the floor (y = 0) grey with ticks every 0.5 m. Each panel follows the pelvis
horizontally; the ticks move with the world, so travel stays visible.

The clip is turned about Y so that frame 0 faces +Z (hips + shoulders, as
HumanML3D does), then each requested view is one row of panels:
  side:  forward (+Z) to the right, up = Y (seen from the body's right)
  front: the body's left (+X) to the viewer's right, up = Y (facing us)
  top:   X to the right, forward (+Z) up (seen from above)

Needs only numpy (no matplotlib): a small rasteriser, a 5x7 bitmap font and
a zlib PNG writer.

  /usr/bin/python3 tools/render_motion.py clip.npy out.png --title walk \
      --frames 8 --views side,front
"""

import argparse
import struct
import sys
import zlib

import numpy as np

PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
LEFT = {1, 4, 7, 10, 13, 16, 18, 20}
RIGHT = {2, 5, 8, 11, 14, 17, 19, 21}
COLOURS = {"left": (210, 40, 40), "right": (40, 80, 210), "mid": (20, 20, 20)}

# 5x7 glyphs, one string of 7 rows of 5 bits ('#' = ink) per character.
FONT_ROWS = {
    "A": " ### #   ##   #######   ##   ##   #", "B": "#### #   ##   ##### #   ##   ##### ",
    "C": " ### #   ##    #    #    #   # ### ", "D": "#### #   ##   ##   ##   ##   ##### ",
    "E": "######    #    #### #    #    #####", "F": "######    #    #### #    #    #    ",
    "G": " ### #   ##    # ####   ##   # ####", "H": "#   ##   ##   #######   ##   ##   #",
    "I": " ###   #    #    #    #    #   ### ", "J": "  ###   #    #    #    ##   # ###  ",
    "K": "#   ##  # # #  ##   # #  #  # #   #", "L": "#    #    #    #    #    #    #####",
    "M": "#   ### ### # ##   ##   ##   ##   #", "N": "#   ###  ## # ##  ###   ##   ##   #",
    "O": " ### #   ##   ##   ##   ##   # ### ", "P": "#### #   ##   ##### #    #    #    ",
    "Q": " ### #   ##   ##   ## # ##  #  ## #", "R": "#### #   ##   ##### # #  #  # #   #",
    "S": " ####" "#    " " ### " "    #" "    #" "#   #" " ### ", "T": "#####  #    #    #    #    #    #  ",
    "U": "#   ##   ##   ##   ##   ##   # ### ", "V": "#   ##   ##   ##   ##   # # #   #  ",
    "W": "#   ##   ##   ## # ## # ## # # # # ", "X": "#   ##   # # #   #   # # #   ##   #",
    "Y": "#   ##   # # #   #    #    #    #  ", "Z": "#####    #   #   #   #   #    #####",
    "0": " ### #   ##  ### # ###  ##   # ### ", "1": "  #   ##    #    #    #    #   ### ",
    "2": " ### #   #    #   #   #   #   #####", "3": "#####" "   # " "  #  " "   # " "    #" "#   #" " ### ",
    "4": "   #   ##  # # #  ######   #    #  ", "5": "######    ####     #    ##   # ### ",
    "6": "  ##  #   #    #### #   ##   # ### ", "7": "#####    #   #   #   #    #    #   ",
    "8": " ### #   ##   # ### #   ##   # ### ", "9": " ### #   ##   # ####    #   #  ##  ",
    " ": "                                   ", ".": "     " "     " "     " "     " "     " " ##  " " ##  ",
    ",": "     " "     " "     " "     " " ##  " " ##  " "#    ", ":": "     ##   ##          ##   ##      ",
    "_": "                              #####", "-": "     " "     " "     " " ### " "     " "     " "     ",
    "=": "          #####     #####          ", "(": "   #   #   #    #    #     #     # ",
    ")": " #     #     #    #    #   #   #   ", "/": "    #    #   #   #   #   #    #    ",
    "+": "       #    #  #####  #    #       ", "%": "##   ##  #   #   #   #   #  ##   ##",
    "'": "  #    #   #                       ", "?": " ### #   #    #   #   #         #  ",
}


def load_joints(path):
    joints = np.load(path).astype(np.float64)
    if joints.ndim == 2 and joints.shape[1] == 66:
        joints = joints.reshape(-1, 22, 3)
    if joints.ndim != 3 or joints.shape[1:] != (22, 3):
        sys.exit(f"{path}: expected shape (T, 22, 3) or (T, 66), got {joints.shape}")
    return joints


def canonicalise(joints):
    """Turns the clip about Y so that frame 0 faces +Z (humanml3d §6.4)."""
    across = (joints[0, 2] - joints[0, 1]) + (joints[0, 17] - joints[0, 16])
    forward = np.cross([0.0, 1.0, 0.0], across)
    forward[1] = 0.0
    forward /= np.linalg.norm(forward) + 1e-12
    angle = np.arctan2(forward[0], forward[2])  # heading of frame 0
    c, s = np.cos(-angle), np.sin(-angle)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return joints @ rot.T


class Canvas:
    def __init__(self, width, height):
        self.img = np.full((height, width, 3), 255, np.uint8)

    def disk(self, x, y, radius, colour):
        h, w, _ = self.img.shape
        x0, x1 = int(max(0, np.floor(x - radius))), int(min(w - 1, np.ceil(x + radius)))
        y0, y1 = int(max(0, np.floor(y - radius))), int(min(h - 1, np.ceil(y + radius)))
        if x0 > x1 or y0 > y1:
            return
        yy, xx = np.mgrid[y0:y1 + 1, x0:x1 + 1]
        mask = (xx - x) ** 2 + (yy - y) ** 2 <= radius * radius
        self.img[y0:y1 + 1, x0:x1 + 1][mask] = colour

    def line(self, p, q, width, colour):
        n = int(np.ceil(np.hypot(q[0] - p[0], q[1] - p[1]))) + 1
        for s in np.linspace(0.0, 1.0, n):
            self.disk(p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]), width / 2.0, colour)

    def text(self, x, y, string, scale=2, colour=(0, 0, 0)):
        for k, ch in enumerate(string.upper()):
            rows = FONT_ROWS.get(ch, FONT_ROWS["?"])
            for r in range(7):
                for c in range(5):
                    if rows[5 * r + c] == "#":
                        x0, y0 = x + (6 * k + c) * scale, y + r * scale
                        self.img[y0:y0 + scale, x0:x0 + scale] = colour


def write_png(path, img):
    h, w, _ = img.shape
    raw = b"".join(b"\x00" + img[r].tobytes() for r in range(h))

    def chunk(tag, data):
        body = tag + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def project(joints, view):
    """(..., 3) → horizontal, vertical (metres), and the depth axis."""
    if view == "side":
        return joints[..., 2], joints[..., 1]
    if view == "front":
        return -joints[..., 0], joints[..., 1]
    if view == "top":
        return joints[..., 0], joints[..., 2]
    sys.exit(f"unknown view {view}")


def render(joints, frames, views, title, panel, fps):
    num = len(frames)
    scale = panel / 2.1  # px per metre: 2.1 m of height per panel
    header = 30
    canvas = Canvas(num * panel, header + len(views) * (panel + 16))
    canvas.text(8, 8, title, scale=2)
    for row, view in enumerate(views):
        top = header + row * (panel + 16)
        hs, vs = project(joints, view)
        for col, t in enumerate(frames):
            left = col * panel
            h, v = hs[t], vs[t]
            centre_h = h[0]
            if view == "top":
                centre_v, base = v[0], top + panel / 2.0
                to_px = lambda a, b: (left + panel / 2.0 + (a - centre_h) * scale,
                                      base - (b - centre_v) * scale)
            else:
                base = top + panel - 0.15 * scale  # floor line
                to_px = lambda a, b: (left + panel / 2.0 + (a - centre_h) * scale,
                                      base - b * scale)
                canvas.line((left + 4, base), (left + panel - 4, base), 2, (160, 160, 160))
                # World ticks every 0.5 m, so travel shows against the floor.
                lo = centre_h - panel / (2 * scale)
                for tick in np.arange(np.ceil(lo / 0.5) * 0.5, lo + panel / scale, 0.5):
                    x, _ = to_px(tick, 0.0)
                    if left + 4 <= x <= left + panel - 4:
                        canvas.line((x, base), (x, base + 6), 2, (160, 160, 160))
            for j in range(1, 22):
                p = PARENTS[j]
                colour = COLOURS["left" if j in LEFT else "right" if j in RIGHT else "mid"]
                canvas.line(to_px(h[p], v[p]), to_px(h[j], v[j]), 3, colour)
            for j in range(22):
                x, y = to_px(h[j], v[j])
                canvas.disk(x, y, 2.5, (0, 0, 0))
            canvas.text(left + 6, top + 4, f"{view} {t / fps:.2f}s", scale=1)
        for col in range(1, num):  # panel separators
            canvas.img[top:top + panel, col * panel] = (200, 200, 200)
    return canvas.img


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", help=".npy joint positions (T, 22, 3) or (T, 66)")
    parser.add_argument("output", help="PNG to write")
    parser.add_argument("--title", default="", help="text above the strip")
    parser.add_argument("--frames", type=int, default=8, help="panels (evenly spaced frames)")
    parser.add_argument("--every", type=int, default=0,
                        help="instead: every K-th frame from --start (--frames panels)")
    parser.add_argument("--start", type=int, default=0, help="first frame with --every")
    parser.add_argument("--views", default="side,front", help="comma list: side, front, top")
    parser.add_argument("--panel", type=int, default=200, help="panel size in pixels")
    parser.add_argument("--fps", type=float, default=20.0, help="frame rate for the labels")
    parser.add_argument("--no-canonical", action="store_true", help="keep the world heading")
    args = parser.parse_args()
    joints = load_joints(args.input)
    if not args.no_canonical:
        joints = canonicalise(joints)
    count = max(1, min(args.frames, len(joints)))
    if args.every > 0:
        frames = np.arange(args.start, len(joints), args.every)[:count]
    else:
        frames = np.linspace(0, len(joints) - 1, count).round().astype(int)
    title = args.title or args.input.split("/")[-1]
    img = render(joints, frames, args.views.split(","), title, args.panel, args.fps)
    write_png(args.output, img)


if __name__ == "__main__":
    main()
