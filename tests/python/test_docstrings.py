# SPDX-License-Identifier: MIT
"""The docstrings of the bound fields carry the units of the C++ comments (issue #29): for every
field of a public C++ struct whose `///<` comment gives a unit in brackets ("[m/s]", "[N m]"),
the Python attribute of the same class and name, where it is bound, says the same unit in
brackets."""

import pathlib
import re

import slosh
from conftest import REPO

# Brackets in the C++ comments that are not units (an index, a stand-in for any unit).
NOT_UNITS = {"k", "i", "n", "weakest_mode", "time"}


def commented_units():
    """(class, field, unit, header) of every struct field whose `///<` comment names a unit."""
    out = []
    for f in sorted((REPO / "include" / "slosh").rglob("*.hpp")):
        text = f.read_text()
        for m in re.finditer(r"^(?:struct|class) (\w+)[^;{]*\{\n(.*?)^\};", text,
                             flags=re.M | re.S):
            for line in m.group(2).splitlines():
                fm = re.match(r"^\s{2}[\w:<>, ]+?\s+(\w+)(?:\s*=\s*[^;]*)?;\s*///<\s*(.*)$", line)
                if not fm:
                    continue
                units = [u for u in re.findall(r"\[([^\]]+)\]", fm.group(2)) if u not in NOT_UNITS]
                if units:
                    out.append((m.group(1), fm.group(1), units[0],
                                str(f.relative_to(REPO / "include"))))
    return out


def test_bound_fields_say_the_units_of_the_cpp_comments():
    modules = [slosh, slosh.tanks] + ([slosh.campaign] if hasattr(slosh, "campaign") else [])
    checked, wrong = 0, []
    for cls, field, unit, header in commented_units():
        for mod in modules:
            c = getattr(mod, cls, None)
            if c is None or not hasattr(c, field):
                continue
            checked += 1
            doc = getattr(c, field).__doc__ or ""
            if f"[{unit}]" not in doc:
                wrong.append(f"{mod.__name__}.{cls}.{field}: C++ ({header}) says [{unit}], "
                             f"Python says {doc.strip()!r}")
            break
    assert checked > 50, f"only {checked} fields compared: the header scan broke"
    assert not wrong, "docstrings without the C++ unit:\n" + "\n".join(wrong)
