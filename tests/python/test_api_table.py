# SPDX-License-Identifier: MIT
"""The table "Every C++ entry point and its Python form" of docs/python.md (issue #29) lists
every public entry point of the C++ headers (tests/python/api_entry_points.py says what one is),
no entry point the headers no longer have, and only Python forms that exist. When a header gains
an entry point, add its row (the --table output proposes one):
PYTHONPATH=build/release/python python3 tests/python/api_entry_points.py --table"""

import warnings

import api_entry_points as api

def api_slosh():
    import slosh

    return slosh


HOW = "PYTHONPATH=build/release/python python3 tests/python/api_entry_points.py --table"


def test_the_extractor_finds_the_known_entry_points():
    eps = api.entry_points()
    for name, kind in [("slosh::loop_margins", "function"), ("slosh::StateSpace", "struct"),
                       ("slosh::Plant", "concept"), ("slosh::tanks::cylinder_model", "function"),
                       ("slosh::spatial::Vehicle", "class"), ("slosh::InputChannel", "enum")]:
        assert eps.get(name, (None,))[0] == kind, (name, eps.get(name))
    assert not [q for q in eps if "::detail::" in q or "::impl::" in q]
    assert len(eps) > 400


def test_every_entry_point_is_in_the_table_and_nothing_else():
    eps = api.entry_points()
    rows = api.table_rows()
    assert rows, f"docs/python.md has no table '{api.TABLE_HEADING}'"
    missing = [q for q in eps if q not in rows]
    assert not missing, f"entry points missing from the table of docs/python.md: {missing}; {HOW}"
    stale = [q for q in rows if q not in eps]
    assert not stale, f"rows of docs/python.md for names no header declares: {stale}"


def test_every_python_form_of_the_table_exists_and_every_dash_says_why():
    bad, silent = [], []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # the former names are listed too
        for q, (forms, note) in api.table_rows().items():
            if not forms and not note.strip():
                silent.append(q)
            for f in forms:
                if f.startswith("slosh.campaign.") and not hasattr(api_slosh(), "campaign"):
                    continue  # a module built without nlohmann-json has no slosh.campaign
                try:
                    api.resolve(f)
                except AttributeError:
                    bad.append(f"{q}: {f}")
    assert not bad, f"Python forms in docs/python.md that the module does not have: {bad}"
    assert not silent, f"rows with neither a Python form nor a reason: {silent}"
