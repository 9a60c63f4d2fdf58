#!/usr/bin/env python3
"""Writes the example grading looks in scenes/looks/ (.cube 3D LUTs, Adobe's Cube LUT
Specification 1.0) from the functions below: the README's grading picture uses one. Each maps
display-encoded RGB in [0, 1] to display-encoded RGB."""
import os


def clamp(x):
    return min(1.0, max(0.0, x))


def teal_orange(r, g, b):
    # Shadows toward teal, highlights toward orange (by luma), then a gentle S-curve.
    y = 0.2126 * r + 0.7152 * g + 0.0722 * b
    hi, lo = y * y, (1.0 - y) * (1.0 - y)
    out = [r + 0.10 * hi - 0.05 * lo, g + 0.03 * hi + 0.02 * lo, b - 0.08 * hi + 0.07 * lo]
    return [clamp(c + 0.35 * c * (1.0 - c) * (c - 0.5)) for c in out]


def write(path, title, f, n):
    with open(path, "w") as out:
        out.write(f'TITLE "{title}"\n# made by tools/make-looks.py\nLUT_3D_SIZE {n}\n')
        for b in range(n):
            for g in range(n):
                for r in range(n):
                    c = f(r / (n - 1), g / (n - 1), b / (n - 1))
                    out.write(f"{c[0]:.6f} {c[1]:.6f} {c[2]:.6f}\n")


root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "looks")
os.makedirs(root, exist_ok=True)
write(os.path.join(root, "teal-orange.cube"), "teal and orange", teal_orange, 17)
