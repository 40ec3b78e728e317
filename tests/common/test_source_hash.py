"""The module-source hash: order, salt and content each change it; the old cache keys stay."""

import hashlib
import inspect
import json
import types

from common.source_hash import source_digest


def test_equals_the_old_keys():
    import csv

    old_runner = hashlib.sha256("".join(inspect.getsource(m) for m in (json, csv)).encode()).hexdigest()[:16]
    assert source_digest(json, csv) == old_runner
    h = hashlib.sha256(b"format=1")
    h.update(inspect.getsource(json).encode())
    assert source_digest("json", salt="format=1") == h.hexdigest()[:16]


def test_sensitive_to_salt_order_and_missing_source():
    import csv

    assert source_digest(json, csv) != source_digest(csv, json)
    assert source_digest(json) != source_digest(json, salt="x")
    fake = types.ModuleType("no_source_here")
    assert source_digest(fake) == hashlib.sha256(b"no_source_here").hexdigest()[:16]
    assert len(source_digest()) == 16
