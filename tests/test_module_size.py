"""One concept per module: no module of the project's packages passes 400 lines."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("worlds", "render", "s3g", "experiments", "common")
MAX_LINES = 400


@pytest.mark.parametrize("package", PACKAGES)
def test_modules_under_400_lines(package):
    if not (ROOT / package).is_dir():
        pytest.skip(f"no {package}/ in this tree")
    sizes = {
        f.relative_to(ROOT).as_posix(): len(f.read_text().splitlines()) for f in sorted((ROOT / package).rglob("*.py"))
    }
    assert sizes, f"package {package} has no modules"
    big = {f: n for f, n in sizes.items() if n > MAX_LINES}
    assert not big, f"modules over {MAX_LINES} lines (split them by concept): {big}"
