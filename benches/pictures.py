#!/usr/bin/env python3
"""Compares two renders of one scene, 8-bit RGB or RGBA PNG files of one size.

    pictures.py A.png B.png R G B

Prints the share of each picture's pixels that show the background colour (R G B in
0..1, matched to within 2/255 per channel), and the mean absolute difference of the two
pictures per channel (in 1/255), as the pictures are and with B mirrored left to right.
"""

import struct
import sys
import zlib


def read_png(path):
    """Width, height and rows of (r, g, b) of an 8-bit, non-interlaced RGB(A) PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit("error: %s is not a PNG file" % path)
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace:
        raise SystemExit("error: %s: only 8-bit RGB/RGBA, non-interlaced" % path)
    channels = 3 if color == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        previous = line
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
    return width, height, rows


def background_share(rows, colour):
    target = [round(255 * c) for c in colour]
    count = sum(
        1 for row in rows for p in row if all(abs(p[k] - target[k]) <= 2 for k in range(3))
    )
    return count / (len(rows) * len(rows[0]))


def difference(a, b, mirror):
    total, n = 0, 0
    for ra, rb in zip(a, b):
        if mirror:
            rb = rb[::-1]
        for p, q in zip(ra, rb):
            total += abs(p[0] - q[0]) + abs(p[1] - q[1]) + abs(p[2] - q[2])
            n += 3
    return total / n


def main():
    if len(sys.argv) != 6:
        raise SystemExit(__doc__)
    colour = [float(c) for c in sys.argv[3:6]]
    wa, ha, a = read_png(sys.argv[1])
    wb, hb, b = read_png(sys.argv[2])
    if (wa, ha) != (wb, hb):
        raise SystemExit("error: the pictures are %dx%d and %dx%d" % (wa, ha, wb, hb))
    print("%.4f %.4f %.2f %.2f" % (
        background_share(a, colour),
        background_share(b, colour),
        difference(a, b, False),
        difference(a, b, True),
    ))


if __name__ == "__main__":
    main()
