#!/usr/bin/env python3
"""The sRGB decode table of io/srgb_decode.h, computed independently of libm: each of the 256
8-bit display values decoded exactly (IEC 61966-2-1: c / 12.92 for c <= 0.04045, else
((c + 0.055) / 1.055) ^ 2.4, c = v / 255) in 80-digit decimal arithmetic, then rounded once
to the nearest float and to the nearest half (ties to even). Prints the bit patterns that
io/srgb_decode_test.cpp pins, and the smallest distance of an exact value from a float or
half rounding boundary, relative to the value: the double computation in io/srgb_decode.cpp
is within a few 1e-16 of the exact value, so a margin far above that means every CPU rounds
to the same float and half.
"""
from decimal import Decimal, getcontext
from fractions import Fraction

getcontext().prec = 80


def exact(v):
    c = Fraction(v, 255)
    if c <= Fraction(4045, 100000):
        return c / Fraction(1292, 100)
    x = (c + Fraction(55, 1000)) / Fraction(1055, 1000)
    d = (Decimal(x.numerator) / Decimal(x.denominator)) ** Decimal("2.4")
    return Fraction(d)


def round_binary(x, mantissa_bits, exponent_bias):
    """(bits, relative distance of x from the nearest rounding midpoint) for a positive
    normal x in a binary format with `mantissa_bits` stored bits."""
    e = 0
    while x >= 2 ** (e + 1):
        e += 1
    while x < 2 ** e:
        e -= 1
    scaled = x / Fraction(2) ** e * 2 ** mantissa_bits  # in [2^m, 2^(m+1))
    low = scaled.numerator // scaled.denominator
    fraction = scaled - low
    m = low + 1 if fraction > Fraction(1, 2) or (fraction == Fraction(1, 2) and low % 2) else low
    margin = abs(fraction - Fraction(1, 2)) / scaled
    return ((e + exponent_bias) << mantissa_bits) + (m - 2 ** mantissa_bits), margin


def main():
    floats, halves, margins = [0], [0], []
    for v in range(1, 256):
        x = exact(v)
        f, fm = round_binary(x, 23, 127)
        h, hm = round_binary(x, 10, 15)
        floats.append(f)
        halves.append(h)
        margins += [fm, hm]
    print("float bits:")
    for i in range(0, 256, 8):
        print("    " + ", ".join("0x%08x" % b for b in floats[i:i + 8]) + ",")
    print("half bits:")
    for i in range(0, 256, 16):
        print("    " + ", ".join("0x%04x" % b for b in halves[i:i + 16]) + ",")
    print("smallest relative margin to a rounding boundary: %.3g" % float(min(margins)))


if __name__ == "__main__":
    main()
