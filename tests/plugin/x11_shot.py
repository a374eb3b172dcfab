#!/usr/bin/env python3
"""x11_shot.py: screenshots of an Xvfb display from `xwd` dumps, standard library only (the
GUI test must not need ImageMagick).

  x11_shot.py png OUT.png BASE.xwd [WIN.xwd@X,Y ...]
      BASE (a `xwd -root` dump) with each window dump pasted at X,Y in the order given
      (bottom to top). Xvfb leaves a popup menu's or dialog's pixels out of the root
      window's image, so each is dumped apart (`xwd -id`) and pasted back.
  x11_shot.py changed A.xwd B.xwd X Y W H
      prints the fraction of pixels in the rectangle that differ between the two dumps.

Reads ZPixmap dumps of 24- and 32-bit TrueColor visuals (Xvfb -screen WxHx24); anything
else is refused with a one-line message, exit 2.
"""
import os
import struct
import sys
import zlib


def fail(message):
    sys.stderr.write("x11_shot: %s\n" % message)
    sys.exit(2)


def read_xwd(path):
    """(width, height, rows of RGB bytes) of an XWD file."""
    try:
        data = open(path, "rb").read()
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    if len(data) < 100:
        fail("%s: too short for an XWD header" % path)
    # XWDFileHeader: 25 big-endian CARD32 (X11/XWDFile.h).
    h = struct.unpack(">25I", data[:100])
    header_size, version, pixmap_format, width, height = h[0], h[1], h[2], h[4], h[5]
    byte_order, bits_per_pixel, bytes_per_line = h[7], h[11], h[12]
    masks, ncolors = (h[14], h[15], h[16]), h[19]
    if version != 7 or pixmap_format != 2 or bits_per_pixel not in (24, 32):
        fail("%s: not a 24/32-bit ZPixmap XWD (version %d, format %d, %d bpp)"
             % (path, version, pixmap_format, bits_per_pixel))
    start = header_size + 12 * ncolors  # XWDColor entries are 12 bytes each
    if len(data) < start + bytes_per_line * height:
        fail("%s: pixel data cut short" % path)
    step = bits_per_pixel // 8
    # Byte k of a pixel holds the channel whose mask covers bits 8k..8k+7 (LSB first).
    def byte_of(mask):
        k = 0
        while k < 4 and not (mask >> (8 * k)) & 0xFF:
            k += 1
        if k == 4 or mask >> (8 * k) != 0xFF:
            fail("%s: channel mask 0x%x is not one byte" % (path, mask))
        return k if byte_order == 0 else step - 1 - k

    offsets = [byte_of(m) for m in masks]
    rows = []
    for y in range(height):
        line = data[start + y * bytes_per_line: start + y * bytes_per_line + width * step]
        out = bytearray(3 * width)
        for c, off in enumerate(offsets):
            out[c::3] = line[off::step]
        rows.append(out)
    return width, height, rows


def write_png(path, width, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    raw = b"".join(b"\0" + bytes(r) for r in rows)
    with open(path + ".part", "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, len(rows), 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))
    os.replace(path + ".part", path)


def composite(out, base, windows):
    width, height, rows = read_xwd(base)
    for spec in windows:
        name, _, at = spec.rpartition("@")
        try:
            x, y = (int(v) for v in at.split(","))
        except ValueError:
            fail("%s: expected WIN.xwd@X,Y" % spec)
        w, h, win = read_xwd(name)
        for j in range(h):
            if 0 <= y + j < height:
                x0, x1 = max(0, x), min(width, x + w)
                if x0 < x1:
                    rows[y + j][3 * x0: 3 * x1] = win[j][3 * (x0 - x): 3 * (x1 - x)]
    write_png(out, width, rows)


def changed(a, b, x, y, w, h):
    wa, ha, ra = read_xwd(a)
    wb, hb, rb = read_xwd(b)
    if (wa, ha) != (wb, hb):
        fail("%s and %s differ in size" % (a, b))
    x1, y1 = min(wa, x + w), min(ha, y + h)
    total = diff = 0
    for j in range(max(0, y), y1):
        pa, pb = ra[j], rb[j]
        for i in range(max(0, x), x1):
            total += 1
            diff += pa[3 * i: 3 * i + 3] != pb[3 * i: 3 * i + 3]
    print("%.4f" % (diff / total if total else 0.0))


def main(argv):
    if len(argv) >= 4 and argv[1] == "png":
        composite(argv[2], argv[3], argv[4:])
    elif len(argv) == 8 and argv[1] == "changed":
        changed(argv[2], argv[3], *(int(v) for v in argv[4:8]))
    else:
        fail("usage: x11_shot.py png OUT.png BASE.xwd [WIN.xwd@X,Y ...] | changed A.xwd B.xwd X Y W H")


if __name__ == "__main__":
    main(sys.argv)
