# SPDX-License-Identifier: MIT
"""README.md, section "From Python": the snippet, run as printed (between its ```python fence),
and a check that it did what it says."""

import re

import numpy as np

from conftest import REPO


def test_readme_snippet_runs():
    readme = (REPO / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    scope = {}
    exec(compile(code, "README.md (From Python)", "exec"), scope)
    tr, tr2 = scope["tr"], scope["tr2"]
    assert tr.t[-1] == 60.0 and tr2.t[-1] == 60.0
    assert tr.x.shape == (len(tr.t), 6)
    assert tr.columns[:4] == ["t", "v_x", "v_z", "theta"]
    # The tuned PD brings the attitude from 2 deg towards 0 within the minute.
    theta = tr.column("theta")
    assert abs(theta[-1]) < 0.1 * abs(theta[0])
    assert np.all(np.isfinite(tr2.x))
