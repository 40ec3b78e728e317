"""Output files follow the user's umask: models, overlays, classify CSVs, caches and planners.

Each run is a subprocess with its own umask, so that the test process keeps its own.
"""

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = r"""
import os, sys
from pathlib import Path
os.umask(int(sys.argv[2], 8))
sys.path.insert(0, sys.argv[3])
from place_sessions import write_session
from experiments.cli import main
from s3g.planner import NNQL

root = Path(sys.argv[1])
data = root / "data"
write_session(data, "EX", 3)
write_session(data, "WI", 2, offset=1)
common = ["--data", str(data), "--session", "EX", "--grid", "3", "1", "--no-progress"]
assert main(["train", *common, "--out", str(root / "out/models/gcn"), "--epochs", "2", "--hidden", "8"]) == 0
assert main(["train", *common, "--out", str(root / "out/models/knn"), "--method", "knn"]) == 0
assert main(["classify", "--model", str(root / "out/models/gcn"), "--data", str(data), "--session", "WI",
             "--session", "EX", "--out", str(root / "out/pred"), "--no-progress"]) == 0
assert main(["classify", "--model", str(root / "out/models/knn"), "--data", str(data), "--session", "WI",
             "--out", str(root / "out/wi.csv"), "--no-progress"]) == 0
png = sorted((data / "labels" / "WI" / "lb3" / "Cam5").iterdir())[0]
assert main(["graph", str(png), "--overlay", str(root / "out/overlay.png")]) == 0
NNQL(2, 2).save(root / "out/planner/nnql.npz")
"""


@pytest.mark.parametrize("umask, file_mode, dir_mode", [(0o022, 0o644, 0o755), (0o027, 0o640, 0o750)])
def test_outputs_follow_the_umask(tmp_path, umask, file_mode, dir_mode):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    here = str(Path(__file__).resolve().parents[1] / "s3g")  # place_sessions
    r = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(tmp_path / "run"), oct(umask), here], env=env, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr[-2000:]
    made = sorted((tmp_path / "run").rglob("*"))
    names = {p.name for p in made}
    assert {"model.pt", "map.npz", "config.json", "predictions_WI.csv", "wi.csv", "overlay.png", "nnql.npz"} <= names
    assert any(p.parent.name == "graphs" and p.suffix == ".npz" for p in made)  # the graph cache
    wrong = [
        (oct(stat.S_IMODE(p.stat().st_mode)), str(p.relative_to(tmp_path)))
        for p in made
        if stat.S_IMODE(p.stat().st_mode) != (dir_mode if p.is_dir() else file_mode)
    ]
    assert wrong == []
