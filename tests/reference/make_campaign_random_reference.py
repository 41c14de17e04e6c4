#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Known answers for the campaign's random draws (tests/campaign/random_test.cpp).

An implementation of Philox4x32-10 written from its definition in Salmon, Moraes, Dror and
Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC 2011 (section 3.3 and the constants
of its Philox tables), not from include/slosh/campaign/random.hpp, followed by the mapping of
(seed, run, parameter name) to a uniform double that docs/campaigns.md section 3 and the
comments of random.hpp / dispersion.hpp document:

  stream  = FNV-1a 64 of the parameter name's bytes
  counter = (run mod 2^32, run div 2^32, stream mod 2^32, stream div 2^32)   (4 x 32-bit words)
  key     = (seed mod 2^32, seed div 2^32)                                  (2 x 32-bit words)
  bits    = out[0] * 2^32 + out[1]         (the first two output words, most significant first)
  u       = (floor(bits / 2^12) + 1/2) / 2^52                                (52 bits, in (0, 1))

The script first checks the generator against the paper's / Random123's three known-answer
vectors for Philox4x32-10 and stops if one differs, then prints the values the test pins
(u as a C++ hexadecimal floating literal: exact). Pure Python 3, no packages. Run from the
repository root:

  python3 tests/reference/make_campaign_random_reference.py
"""

import sys
from fractions import Fraction

MASK32 = 0xFFFFFFFF
MASK64 = 0xFFFFFFFFFFFFFFFF

# Philox-4x32 multipliers (M0, M1) and Weyl-sequence key increments (W0 = golden ratio,
# W1 = sqrt(3) - 1, as 32-bit fractions), from the paper.
PHILOX_M0 = 0xD2511F53
PHILOX_M1 = 0xCD9E8D57
PHILOX_W0 = 0x9E3779B9
PHILOX_W1 = 0xBB67AE85


def mulhilo(a, b):
    """(high word, low word) of the 64-bit product of two 32-bit words."""
    p = a * b
    return p >> 32, p & MASK32


def philox4x32(counter, key, rounds=10):
    """Philox-4x32-R: the counter (L0, R0, L1, R1) is transformed by R rounds of the S-box
    L0' = mulhi(M1, L1) ^ R0 ^ k0 ... with the two multiplied words exchanged between rounds,
    and the key (k0, k1) is advanced by the Weyl increments (W0, W1) before each round after
    the first."""
    x0, x1, x2, x3 = counter
    k0, k1 = key
    for r in range(rounds):
        if r:
            k0 = (k0 + PHILOX_W0) & MASK32
            k1 = (k1 + PHILOX_W1) & MASK32
        hi0, lo0 = mulhilo(PHILOX_M0, x0)
        hi1, lo1 = mulhilo(PHILOX_M1, x2)
        x0, x1, x2, x3 = hi1 ^ x1 ^ k0, lo1, hi0 ^ x3 ^ k1, lo0
    return x0, x1, x2, x3


# Known-answer vectors for Philox4x32-10 (counter, key, output), as published with the paper's
# Random123 library (tests/kat_vectors).
KAT = [
    ((0x00000000, 0x00000000, 0x00000000, 0x00000000), (0x00000000, 0x00000000),
     (0x6627E8D5, 0xE169C58D, 0xBC57AC4C, 0x9B00DBD8)),
    ((0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF), (0xFFFFFFFF, 0xFFFFFFFF),
     (0x408F276D, 0x41C83B0E, 0xA20BC7C6, 0x6D5451FD)),
    ((0x243F6A88, 0x85A308D3, 0x13198A2E, 0x03707344), (0xA4093822, 0x299F31D0),
     (0xD16CFE09, 0x94FDCCEB, 0x5001E420, 0x24126EA1)),
]


def fnv1a64(name):
    h = 0xCBF29CE484222325
    for byte in name.encode("utf-8"):
        h ^= byte
        h = (h * 0x100000001B3) & MASK64
    return h


def words(v):
    return v & MASK32, (v >> 32) & MASK32


def uniform01(seed, run, stream):
    """The exact rational u in (0, 1) of (seed, run, stream)."""
    out = philox4x32(words(run) + words(stream), words(seed))
    bits = (out[0] << 32) | out[1]
    return (Fraction(bits >> 12) + Fraction(1, 2)) / 2**52


# (seed, run, parameter name) triples the test pins: full 64-bit seeds, runs and streams with
# non-zero high words, and seeds / runs that differ only above bit 31.
CASES = [
    (0xFEDCBA9876543210, 0, "body.F"),
    (0xFEDCBA9876543210, (1 << 32) + 7, "pendulums[0].b"),
    (0x0000000100000007, 3, "body.F"),  # seed 7 + 2^32
    (0x0000000000000007, 3, "body.F"),  # seed 7
    (0xFFFFFFFFFFFFFFFF, 0xFFFFFFFFFFFFFFFF, "modes[1].zeta"),
]


def main():
    for ctr, key, expected in KAT:
        got = philox4x32(ctr, key)
        if got != expected:
            sys.exit("Philox4x32-10 known answer failed: counter %s key %s gave %s, expected %s"
                     % ([hex(w) for w in ctr], [hex(w) for w in key], [hex(w) for w in got],
                        [hex(w) for w in expected]))
    print("// Philox4x32-10: the 3 known-answer vectors reproduced.")
    print("// FNV-1a 64 of \"a\" = 0x%016x (published: 0xaf63dc4c8601ec8c)" % fnv1a64("a"))
    if fnv1a64("a") != 0xAF63DC4C8601EC8C:
        sys.exit("FNV-1a known answer failed")
    for seed, run, name in CASES:
        stream = fnv1a64(name)
        out = philox4x32(words(run) + words(stream), words(seed))
        u = uniform01(seed, run, stream)
        f = float(u)
        assert Fraction(f) == u, "u must be exactly representable"
        assert 0 < f < 1
        print("// seed 0x%016x, run 0x%016x, name \"%s\" (stream 0x%016x)" % (seed, run, name, stream))
        print("//   philox words %s" % " ".join("%08x" % w for w in out))
        print("{0x%016xull, 0x%016xull, \"%s\", %s},  // %r" % (seed, run, name, f.hex(), f))


if __name__ == "__main__":
    main()
