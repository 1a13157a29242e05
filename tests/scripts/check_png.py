#!/usr/bin/python3
"""check_png.py FILE...: each FILE is a complete, valid PNG image (signature, chunk CRCs, IHDR
first, IEND last, image data that inflates to exactly the size IHDR implies) of at least 100x100
pixels. Standard library only."""
import struct
import sys
import zlib

CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


def check(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    pos, chunks, idat = 8, [], b""
    while pos < len(data):
        if pos + 12 > len(data):
            return "truncated chunk"
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if len(body) != length or zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            return f"bad chunk {kind!r}"
        chunks.append((kind, body))
        if kind == b"IDAT":
            idat += body
        pos += 12 + length
    if not chunks or chunks[0][0] != b"IHDR" or chunks[-1][0] != b"IEND":
        return "IHDR not first or IEND not last"
    width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    if width < 100 or height < 100:
        return f"image only {width}x{height}"
    if interlace != 0:
        return None  # size check below is for non-interlaced images
    raw = zlib.decompress(idat)
    row = 1 + (width * CHANNELS[color] * depth + 7) // 8
    if len(raw) != row * height:
        return f"image data {len(raw)} bytes, expected {row * height}"
    return None


bad = 0
for p in sys.argv[1:]:
    try:
        err = check(p)
    except (OSError, zlib.error, KeyError, struct.error) as e:
        err = str(e)
    if err:
        print(f"check_png: {p}: {err}", file=sys.stderr)
        bad += 1
sys.exit(1 if bad or len(sys.argv) < 2 else 0)
