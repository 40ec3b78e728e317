"""The data flow is one way: worlds -> render -> s3g -> experiments.

`s3g` must run on real data with no simulator, so it may not import `worlds`
or `render` (nor pybullet); `worlds` may not import pybullet or torch; `common`
(shared helpers) imports no other package of the project.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {
    "s3g": {"worlds", "render", "experiments", "pybullet"},
    "worlds": {"render", "s3g", "experiments", "pybullet", "torch"},
    "render": {"s3g", "experiments", "torch"},
    "common": {"worlds", "render", "s3g", "experiments", "pybullet", "torch", "cv2"},
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module.split(".")[0])
    return out


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_no_backward_imports(package):
    files = sorted((ROOT / package).rglob("*.py"))
    assert files, f"package {package} has no modules"
    for f in files:
        bad = _imports(f) & FORBIDDEN[package]
        assert not bad, f"{f.relative_to(ROOT)} imports {sorted(bad)}"
