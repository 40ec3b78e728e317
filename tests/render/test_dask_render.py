"""Rendering on a Dask LocalCluster: byte-identical to the local render, even when a worker is killed mid-run."""

from __future__ import annotations

import importlib.util
import os
import signal
import threading
import time

import pytest

import worlds
from common.files import is_temp_name
from render import CameraSpec, render_dataset

if importlib.util.find_spec("distributed") is None:
    pytest.skip("dask.distributed not installed (pip install -e '.[dask]')", allow_module_level=True)

from experiments.executors import DaskExecutor, LocalProcessExecutor  # noqa: E402

CAM = CameraSpec(64, 80, 20.0)
STEP = 1.0
SESSIONS = ["WI", "SU"]


def _all_files(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def world_json(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "world.json"
    path.write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
    return path


@pytest.fixture(scope="module")
def reference(world_json, tmp_path_factory):
    """The local render: in this process, one chunk after another."""
    out = tmp_path_factory.mktemp("ref") / "A"
    summary = render_dataset(world_json, SESSIONS, out, camera=CAM, step=STEP, workers=1, progress=False)
    return out, summary


@pytest.fixture(scope="module")
def dask2():
    with DaskExecutor.local_cluster(2) as ex:
        yield ex


def test_local_cluster_render_is_byte_identical(reference, world_json, dask2, tmp_path):
    ref, summary = reference
    assert sum(summary.frames.values()) >= 150
    out = tmp_path / "D"
    got = render_dataset(
        world_json, SESSIONS, out, camera=CAM, step=STEP, executor=dask2, chunk_frames=12, progress=False
    )
    assert got.rendered == sum(summary.frames.values())
    assert got.content_sha256 == summary.content_sha256
    assert _all_files(out) == _all_files(ref)  # manifest.json included


def test_progress_counts_finished_chunks(reference, world_json, dask2, tmp_path, capsys):
    render_dataset(
        world_json, ["WI"], tmp_path / "P", camera=CAM, step=STEP, executor=dask2, chunk_frames=32, progress=True
    )
    err = capsys.readouterr().err
    n = reference[1].frames["WI"]
    chunks = -(-n // 32)
    assert f"chunks {chunks}/{chunks}" in err and f"{n}/{n}" in err


def _kill_mid_run(world_json, out, executor, pids) -> tuple[bool, object]:
    """Render on ``executor`` in a thread, SIGKILL one worker once a few frames exist; (killed mid-run, summary)."""
    box: dict = {}

    def work():
        try:
            box["summary"] = render_dataset(
                world_json, SESSIONS, out, camera=CAM, step=STEP, executor=executor, chunk_frames=4, progress=False
            )
        except BaseException as exc:  # re-raised in the test thread
            box["error"] = exc

    th = threading.Thread(target=work)
    th.start()
    labels = out / "labels" / "WI" / "lb3" / "Cam5"
    deadline, mid_run = time.monotonic() + 60, False
    while th.is_alive() and time.monotonic() < deadline:
        if labels.is_dir() and len(list(labels.glob("*.png"))) >= 8:
            mid_run = not (out / "manifest.json").exists()
            os.kill(pids()[0], signal.SIGKILL)
            break
        time.sleep(0.002)
    th.join(120)
    if "error" in box:
        raise box["error"]
    return mid_run, box.get("summary")


def test_local_processes_survive_a_killed_worker(reference, world_json, tmp_path):
    ref, summary = reference
    out = tmp_path / "L"
    with LocalProcessExecutor(2) as ex:
        mid_run, got = _kill_mid_run(world_json, out, ex, lambda: list(ex.worker_pids().values()))
    assert mid_run, "the render finished before a worker could be killed"
    assert ex.restarts == 1  # the broken pool was replaced and its unfinished chunks ran again
    assert got.content_sha256 == summary.content_sha256
    assert not any(is_temp_name(p.name) for p in out.rglob("*"))
    assert _all_files(out) == _all_files(ref)


def test_dask_survives_a_killed_worker(reference, world_json, dask2, tmp_path):
    ref, summary = reference
    out = tmp_path / "K"

    in_flight = []

    def busy_worker_pids():
        # The worker with the most of our chunks assigned to it right now, first.
        pids, busy = dask2.worker_pids(), dask2.client.processing()
        addr = max(pids, key=lambda a: len(busy.get(a, ())))
        in_flight.append(len(busy.get(addr, ())))
        return [pids[addr]]

    before = set(dask2.worker_pids().values())
    mid_run, got = _kill_mid_run(world_json, out, dask2, busy_worker_pids)
    assert mid_run and in_flight[0] > 0, "the render finished before a worker could be killed"
    assert got.content_sha256 == summary.content_sha256
    assert not any(is_temp_name(p.name) for p in out.rglob("*"))
    assert _all_files(out) == _all_files(ref)
    # The nanny restarts the killed worker (a new process).
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not (
        len(dask2.worker_pids()) == 2 and set(dask2.worker_pids().values()) != before
    ):
        time.sleep(0.2)
    assert len(dask2.worker_pids()) == 2 and set(dask2.worker_pids().values()) != before


def test_cli_render_against_a_scheduler_address(reference, world_json, dask2, tmp_path, capsys):
    from experiments.cli import main

    ref, summary = reference
    out = tmp_path / "CLI"
    argv = [
        "render",
        "--world",
        str(world_json),
        "--sessions",
        ",".join(SESSIONS),
        "--out",
        str(out),
        "--size",
        "64x80",
        "--focal",
        "20",
        "--step",
        str(STEP),
        "--no-progress",
    ]
    address = dask2.client.scheduler.address  # tcp://127.0.0.1:PORT, as `dask scheduler` prints
    assert address.startswith("tcp://")
    assert main(argv + ["--scheduler", address, "--chunk-frames", "8"]) == 0
    assert summary.content_sha256[:16] in capsys.readouterr().out
    assert _all_files(out) == _all_files(ref)
    assert main(argv + ["--scheduler", "dask://nowhere"]) == 2
    assert "--scheduler 'dask://nowhere'" in capsys.readouterr().err
    assert main(argv + ["--chunk-frames", "0"]) == 2
    assert len(dask2.worker_pids()) == 2  # the CLI closed its client, not the cluster
