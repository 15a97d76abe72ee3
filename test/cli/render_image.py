"""Measures a polyp-cad rendering (PNG, 8-bit RGB as vtkPNGWriter writes it): size, the share of pixels the
wall covers, and the pixels of each line colour away from the legend and the scale bar.
usage: render_image.py IMAGE.png  -> one JSON object on standard output"""
import json
import struct
import sys
import zlib

import numpy as np


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(path + ": not a PNG")
    at, chunks, header = 8, [], None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            chunks.append(body)
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {2: 3, 6: 4}[colour]
    if depth != 8 or interlace != 0:
        sys.exit(path + ": only 8-bit non-interlaced PNGs")
    raw = zlib.decompress(b"".join(chunks))
    stride = width * channels
    rows = np.zeros((height, stride), dtype=np.int32)
    previous = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        if kind == 0:
            out = line
        elif kind == 2:
            out = (line + previous) & 255
        else:  # sub, average, paeth: left neighbour dependent, done pixel by pixel
            out = np.zeros(stride, dtype=np.int32)
            for x in range(stride):
                a = out[x - channels] if x >= channels else 0
                b = previous[x]
                c = previous[x - channels] if x >= channels else 0
                if kind == 1:
                    p = a
                elif kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                out[x] = (line[x] + p) & 255
        rows[y] = out
        previous = out
    return rows.reshape(height, width, channels)[:, :, :3]


image = read_png(sys.argv[1])
height, width = image.shape[:2]
r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
background = (np.abs(r - 15) <= 6) & (np.abs(g - 15) <= 6) & (np.abs(b - 20) <= 6)
# The legend is in the top rows, the scale bar in the bottom rows: the scene is what lies between.
scene = np.zeros((height, width), dtype=bool)
scene[int(0.20 * height):int(0.88 * height), :] = True
red = scene & (r > 110) & (r > 2 * g) & (r > 2 * b)
blue = scene & (b > 110) & (b > 1.6 * r) & (b > 1.25 * g)
yellow = scene & (r > 150) & (g > 110) & (b < 0.45 * g)
print(json.dumps({
    "width": int(width), "height": int(height),
    "covered": round(float((~background[scene]).mean()), 4),
    "red": int(red.sum()), "blue": int(blue.sum()), "yellow": int(yellow.sum()),
}))
