"""The README's Python example runs as written, on the real files it names."""

import os
import re
from pathlib import Path

from conftest import REPOSITORY, shared_data


def readme_python_block() -> str:
    text = (REPOSITORY / "README.md").read_text()
    section = text.split("## Use from Python", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_example_learns_and_saves_grasps(tmp_path, capsys):
    code = readme_python_block()
    data = shared_data()
    # The example names the files as a user has them; here they are in the shared data.
    code = code.replace('"franka_hand.urdf"', repr(str(data / "grippers/franka_hand/franka_hand.urdf")))
    code = code.replace('"019_pitcher_base.obj"', repr(str(data / "objects/019_pitcher_base.obj")))
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    import numpy as np

    saved = np.load(tmp_path / "grasps.npz")
    assert saved["poses"].shape[1] == 7 and len(saved["poses"]) >= 1
    assert f"{len(saved['poses'])} grasps" in capsys.readouterr().out
