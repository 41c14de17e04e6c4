# SPDX-License-Identifier: MIT
"""What the Octave cross-checks (octave_margins.py, octave_spatial_margins.py) share: finding
Octave with its control package, and comparing numbers."""

import math
import shutil
import subprocess

SKIP = 77  # ctest: skipped (SKIP_RETURN_CODE)


def find_octave(who, given=None):
    """The Octave executable with the control package loaded, or None after printing why the
    check is skipped (`who` names the script in the message)."""
    octave = given or shutil.which("octave-cli") or shutil.which("octave")
    if not octave or not shutil.which(octave):
        print(f"{who}: Octave is not installed ({octave or 'octave-cli, octave'}): skipped")
        return None
    probe = subprocess.run([octave, "--no-gui", "-q", "--eval", "pkg load control"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"{who}: Octave's control package is not installed (octave-control): "
              f"skipped\n{probe.stderr}")
        return None
    return octave


def number(text):
    """A CSV field as a float: inf, NaN for an empty or undefined field."""
    return math.inf if text == "inf" else (math.nan if text in ("", "nan", "undefined")
                                           else float(text))


def close(a, b, rel):
    """a and b agree to `rel` (both infinite of the same sign, or both NaN, count as equal)."""
    if math.isinf(a) or math.isinf(b):
        return a == b
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= rel * max(abs(a), abs(b))
