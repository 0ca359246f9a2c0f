#!/usr/bin/env python3
"""Check PNG images independently of gnuplot: png.py WxH FILE... [WxH FILE...]

Each FILE must be a PNG (signature, IHDR) of the size before it whose decoded
pixels (zlib on the IDAT chunks, the five row filters undone) are not all one
colour.  Prints one line per failure; exits 1 if any.  With --bottom N
before them (any size), the files' last N pixel rows must instead be one
colour: nothing drawn runs off the bottom of the image."""
import struct
import sys
import zlib


def check(path, want_w, want_h, bottom=0):
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        return 'not a PNG (signature)'
    pos, idat, ihdr = 8, b'', None
    while pos + 8 <= len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b'IHDR':
            ihdr = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat += body
        elif kind == b'IEND':
            break
        pos += 12 + length
    if not ihdr:
        return 'no IHDR chunk'
    w, h, depth, ctype, _, _, interlace = ihdr
    if not bottom and (w, h) != (want_w, want_h):
        return 'size %dx%d, not %dx%d' % (w, h, want_w, want_h)
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
    if depth != 8 or not channels or interlace:
        return 'unexpected PNG form (depth %d, colour type %d, interlace %d)' % (depth, ctype, interlace)
    raw = zlib.decompress(idat)
    bpp, stride = channels, w * channels
    if len(raw) != h * (stride + 1):
        return 'decoded %d bytes, not %d' % (len(raw), h * (stride + 1))
    prev = bytearray(stride)
    colours = set()
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            elif f != 0:
                return 'row %d: unknown filter %d' % (y, f)
        if not bottom or y >= h - bottom:
            for x in range(0, stride, bpp):
                colours.add(bytes(line[x:x + bpp]))
        if bottom and len(colours) > 1:
            return 'drawn in the last %d rows' % bottom
        if not bottom and len(colours) >= 3:
            return None
        prev = line
    if bottom:
        return None
    if len(colours) < 3:
        return 'one flat colour (%d distinct)' % len(colours)
    return None


bad = 0
w = h = None
bottom = 0
args = sys.argv[1:]
if args[:1] == ['--bottom']:
    bottom, args = int(args[1]), args[2:]
for arg in args:
    size = arg.split('x')
    if len(size) == 2 and size[0].isdigit() and size[1].isdigit():
        w, h = int(size[0]), int(size[1])
        continue
    why = check(arg, w, h, bottom)
    if why:
        print('%s: %s' % (arg, why))
        bad = 1
sys.exit(bad)
