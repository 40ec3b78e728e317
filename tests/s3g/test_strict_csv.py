"""Ground-truth CSVs: a NaN or infinite value outside NCLT's all-NaN gap rows is an error naming row and column."""

import numpy as np
import pytest

from s3g.datasets import parse_groundtruth_lines, read_groundtruth
from s3g.errors import DatasetError

GOOD = "1000,1.0,2.0,0.0,0.0,0.0,0.5"


@pytest.mark.parametrize(
    "row, column",
    [
        ("2000,nan,2.0,0.0,0.0,0.0,0.5", "x"),
        ("2000,1.0,2.0,0.0,0.0,0.0,NaN", "yaw"),
        ("2000,1.0,inf,0.0,0.0,0.0,0.5", "y"),
        ("2000,1.0,2.0,-inf,0.0,0.0,0.5", "z"),
        ("2000,1.0,2.0,0.0,1e999,0.0,0.5", "roll"),
        ("nan,1.0,2.0,0.0,0.0,0.0,0.5", "utime"),
        ("inf,nan,nan,nan,nan,nan,nan", "utime"),
    ],
)
def test_non_finite_pose_names_file_row_and_column(tmp_path, row, column):
    p = tmp_path / "groundtruth_X.csv"
    p.write_text(f"{GOOD}\n{row}\n")
    with pytest.raises(DatasetError) as exc:
        read_groundtruth(p)
    assert str(exc.value).startswith(f"{p}: row 2, column {column}: expected a finite number")


def test_all_nan_gap_rows_are_still_skipped():
    t, poses, n_nan = parse_groundtruth_lines([GOOD, "2000,nan,nan,nan,nan,nan,nan", "3000,0,0,0,0,0,0"])
    assert t.tolist() == [1000, 3000] and n_nan == 1 and np.isfinite(poses).all()
