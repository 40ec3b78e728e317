"""Table A under another label source, and the learned segmenter's per-season scores.

:func:`run_label_source` reruns the protocol with ``cfg.labels`` replaced (every session's
labels from that source, :mod:`experiments.run.labels`) restricted to Table A: the four
Table A GCNs, the kNN/NBNN tables of the pairs and the planners' training domains, and
every Table A cell (GCN, kNN, NBNN x S/BRS x merge/no merge x VPR/VPR+VP). Seeds, cells and
their bootstrap keys are those of :func:`experiments.report.results.build_results`, so under
``gt`` it gives the main run's Table A cells exactly (the stage cache serves the models and
planners). For a segmenter source it also scores the written labels against the ground
truth per session (:func:`label_scores`: a confusion over every frame, no second inference).
"""

from __future__ import annotations

import numpy as np

from common.seeds import derive_seed
from experiments.run.config import ExperimentConfig
from experiments.run.experiment import GCN_SPECS, METHODS, TABLE_A_COMBOS, Experiment
from experiments.run.pipeline import Pipeline
from experiments.run.protocol import pair_name, summarize_cell
from experiments.run.source import DataSource

__all__ = ["TableAExperiment", "table_a_cells", "label_scores", "run_label_source"]


class TableAExperiment(Experiment):
    """The runner restricted to Table A (no Table B, season confusion or planning stage)."""

    gcn_specs = tuple(s for s in GCN_SPECS if s[2] and (s[0], s[1]) in TABLE_A_COMBOS)

    def _score_requests(self) -> list[tuple[str, str, bool, bool, str, str]]:
        cfg, ex = self.cfg, self.cfg.train_session
        maps = sorted({m for m, _ in cfg.pairs})
        req = [("gcn", f, mg, e, "-", q) for f, mg, e in self.gcn_specs for q in self.seasons]
        for meth in ("knn", "nbnn"):
            for f, mg in TABLE_A_COMBOS:
                req += [(meth, f, mg, False, ex, m) for m in maps]
                req += [(meth, f, mg, False, m, t) for m, t in cfg.pairs]
        return list(dict.fromkeys(req))

    def _cells(self) -> list[tuple[str, str, bool, bool, tuple[str, ...]]]:
        pols = (self.cfg.passive, "nnql")
        return [(meth, f, mg, meth == "gcn", pols) for meth in METHODS for f, mg in TABLE_A_COMBOS]

    def run(self) -> TableAExperiment:
        self.build_graphs()
        self.train_models()
        self.compute_scores()
        self.train_planners()
        self.evaluate()
        return self


def table_a_cells(exp: Experiment) -> list[dict]:
    """Table A's cells of a finished run, as ``results["table_a"]["cells"]`` holds them (learned planner aside)."""
    cfg, out = exp.cfg, []
    for meth in METHODS:
        for f, mg in TABLE_A_COMBOS:
            e = meth == "gcn"
            for mode, pol in (("vpr", cfg.passive), ("vpr+vp", "nnql")):
                per_pair = {pair_name(p): exp.episode_stats(meth, f, mg, e, p, pol) for p in cfg.pairs}
                rng = np.random.default_rng(derive_seed(cfg.seed, "bootstrap", meth, f, int(mg), pol, bits=32))
                cell = summarize_cell(per_pair, rng=rng, cfg=cfg)
                name = "nnql-paper" if pol == "nnql" else pol
                out.append(
                    {"method": meth, "mode": mode, "feature": f, "merge": mg, "edges": e, "policy": name, **cell}
                )
    return out


def label_scores(gt: DataSource, src: DataSource, codes: list[str]) -> dict[str, dict]:
    """Per session code: :func:`s3g.segment_eval.iou_scores` of ``src``'s labels against ``gt``'s, every frame."""
    from s3g.datasets import load_session
    from s3g.label_io import read_label_png
    from s3g.segment_eval import confusion, iou_scores

    out = {}
    for code in codes:
        folder = gt.sessions[code]
        truth = load_session(gt.root, folder, labels_root=gt.labels_root)
        pred = {f.utime: f.label_path for f in load_session(src.root, folder, labels_root=src.labels_root).frames}
        conf = np.zeros((19, 19), np.int64)
        for f in truth.frames:
            conf += confusion(read_label_png(pred[f.utime]), read_label_png(f.label_path))
        out[code] = {**iou_scores(conf), "frames": len(truth.frames)}
    return out


def run_label_source(cfg: ExperimentConfig, pipe: Pipeline, src: DataSource, labels: str) -> dict:
    """Table A of ``cfg`` with ``labels`` as the label source; JSON-ready.

    Returns:
        ``{"labels": record, "table_a": cells, "segmentation": per-session scores}`` (the last only
        for a source other than ``gt``; its ``season`` field is the session's season code).
    """
    exp = TableAExperiment(src, cfg.replace(labels=labels), pipe).run()
    res = {"labels": exp.labels_info, "table_a": table_a_cells(exp)}
    if exp.labels_info["labels"] != "gt":
        res["segmentation"] = label_scores(src, exp.src, list(cfg.sessions))
        res["segmentation_train_session"] = cfg.train_session
    return res
