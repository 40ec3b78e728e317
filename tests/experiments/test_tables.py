"""Table A / Table B Markdown and the computed expectation checks, on hand-made results."""

from __future__ import annotations

import copy
import re

import pytest

from experiments.report.results import expectations
from experiments.report.tables import (
    BLANK_IN_PAPER,
    NOT_RETRIEVED,
    format_cell,
    table_a_markdown,
    table_b_markdown,
)

PAIRS = [["WI", "SP"], ["SP", "SU"], ["SU", "AU"], ["AU", "WI"]]
BASE = {"gcn": 60.0, "knn": 40.0, "nbnn": 20.0}


def _cell(v):
    return {"top1_pct": v, "ci95_pct": [v - 2.0, v + 2.0]}


def _results():
    cells = []
    for meth, base in BASE.items():
        for mode, bonus in (("vpr", 0.0), ("vpr+vp", 5.0)):
            for feat, fb in (("s", 0.0), ("brs", 10.0)):
                for merge in (True, False):
                    cells.append(
                        {
                            "method": meth,
                            "mode": mode,
                            "feature": feat,
                            "merge": merge,
                            **_cell(base + bonus + fb + (1.0 if merge else 0.0)),
                        }
                    )
    rows = [
        {
            "pair": f"{m}-{t}",
            "map": m,
            "test": t,
            "cells": {"brs": _cell(50.0 + i), "grid": _cell(30.0), "3hot": _cell(45.0)},
        }
        for i, (m, t) in enumerate(PAIRS)
    ]
    return {
        "protocol": {
            "pairs": PAIRS,
            "episodes_per_pair": 100,
            "viewpoints_per_episode": 11,
            "ci_method": "95 % bootstrap",
            "passive_desc": "random step",
        },
        "table_a": {"cells": cells},
        "table_b": {
            "method": "gcn",
            "mode": "vpr",
            "merge": True,
            "features": ["brs", "grid", "3hot"],
            "rows": rows,
            "mean": {"pair": "mean", "cells": {f: _cell(40.0) for f in ("brs", "grid", "3hot")}},
        },
    }


def _rows(md):
    return [
        line
        for line in md.splitlines()
        if line.startswith("| ") and not line.startswith("| Method") and not line.startswith("| Pair")
    ]


def test_format_cell():
    assert format_cell({"top1_pct": 62.345, "ci95_pct": [58.11, 66.04]}) == "62.3 [58.1, 66.0]"
    assert format_cell(None) == "not run"


def test_table_a_every_cell_and_paper_column():
    md = table_a_markdown(_results())
    rows = _rows(md)
    assert len(rows) == 6  # 3 methods x (VPR, VPR+VP)
    for row in rows:
        cols = [c.strip() for c in row.strip("|").split("|")]
        assert len(cols) == 2 + 8
        ours, paper = cols[2::2], cols[3::2]
        assert all(re.fullmatch(r"\d+\.\d \[\d+\.\d, \d+\.\d\]", c) for c in ours)
        assert NOT_RETRIEVED not in paper  # every cell of the paper's Table A is on file
        assert all(p == BLANK_IN_PAPER or re.fullmatch(r"\d+\.\d", p) for p in paper)
    gcn_vpr = [c.strip() for c in rows[0].strip("|").split("|")]
    assert gcn_vpr[:2] == ["GCN", "VPR"]
    # column order: S merge, BRS merge, S no-merge, BRS no-merge; GCN VPR S merge = 60 + 1
    assert gcn_vpr[2] == "61.0 [59.0, 63.0]" and gcn_vpr[4] == "71.0 [69.0, 73.0]" and gcn_vpr[6] == "60.0 [58.0, 62.0]"
    knn_vp = [c.strip() for c in rows[3].strip("|").split("|")]
    assert (
        knn_vp[:2] == ["kNN", "VPR+VP (nnql-paper, the paper's planner)"]
        and knn_vp[3] == BLANK_IN_PAPER
        and knn_vp[5] == BLANK_IN_PAPER
    )
    # The paper's figures (shared/paper/README.md): GCN VPR 11.7, 18.9, 12.0, 19.1; NBNN VPR 1.3, 3.4, 1.4, 3.5.
    assert gcn_vpr[3::2] == ["11.7", "18.9", "12.0", "19.1"]
    nbnn_vpr = [c.strip() for c in rows[4].strip("|").split("|")]
    assert nbnn_vpr[:2] == ["NBNN", "VPR"] and nbnn_vpr[3::2] == ["1.3", "3.4", "1.4", "3.5"]
    gcn_vp = [c.strip() for c in rows[1].strip("|").split("|")]
    # The paper has VPR+VP only for GCN, BRS, merge (30.6).
    assert gcn_vp[3::2] == [BLANK_IN_PAPER, "30.6", BLANK_IN_PAPER, BLANK_IN_PAPER]


def test_table_a_best_learned_row_headline_cell_only():
    res = _results()
    learned = {"method": "gcn", "mode": "vpr+vp", "feature": "brs", "merge": True, "policy": "fq-final"}
    res["table_a"]["cells"].append({**learned, "learned": True, "episodes_per_pair": 300, **_cell(88.0)})
    rows = _rows(table_a_markdown(res))
    assert len(rows) == 7
    cols = [c.strip() for c in rows[2].strip("|").split("|")]
    assert cols[:2] == ["GCN", "VPR+VP (fq-final, best learned planner)"]
    assert cols[2::2] == ["not run", "88.0 [86.0, 90.0]", "not run", "not run"]
    assert cols[3::2] == [BLANK_IN_PAPER] * 4
    # the paper planner's row still shows its own cell, not the learned one
    gcn_vp = [c.strip() for c in rows[1].strip("|").split("|")]
    assert gcn_vp[1] == "VPR+VP (nnql-paper, the paper's planner)" and gcn_vp[4] == "76.0 [74.0, 78.0]"
    assert "headline cell only" in table_a_markdown(res) and "300" in table_a_markdown(res)


def test_table_b_rows():
    md = table_b_markdown(_results())
    rows = _rows(md)
    assert [r.split("|")[1].strip() for r in rows] == ["WI -> SP", "SP -> SU", "SU -> AU", "AU -> WI", "mean"]
    assert "52.0 [50.0, 54.0]" in rows[2]
    # Paper (shared/paper/README.md) BRS 1-hot: (WI, SP) 21.7, (AU, WI) 15.3; mean of the four pairs 18.9.
    cols = [[c.strip() for c in r.strip("|").split("|")] for r in rows]
    feats = _results()["table_b"]["features"]
    brs = 2 + 2 * feats.index("brs")
    assert cols[0][brs] == "21.7" and cols[3][brs] == "15.3" and cols[4][brs] == "18.9"


def test_expectations_are_computed_from_the_cells():
    res = _results()
    ex = {e["claim"]: e for e in expectations(res)}
    for e in ex.values():
        assert e["all_hold"] and e["headline_holds"] and e["holds_in"] == e["of"]
    broken = copy.deepcopy(res)
    for c in broken["table_a"]["cells"]:
        if c["method"] == "knn" and c["mode"] == "vpr" and c["feature"] == "brs" and c["merge"]:
            c["top1_pct"] = 99.0  # kNN now beats GCN in the headline cell
    ex2 = {e["claim"]: e for e in expectations(broken)}
    e = ex2["GCN beats kNN, which beats NBNN"]
    assert not e["headline_holds"] and not e["all_hold"] and e["holds_in"] == e["of"] - 1
    assert e["headline_values_pct"] == [pytest.approx(71.0), 99.0]
    # BRS vs S for kNN VPR merge still holds (99 > 41); VPR+VP vs VPR for that cell now fails
    assert ex2["VPR+VP beats VPR"]["holds_in"] == ex2["VPR+VP beats VPR"]["of"] - 1
