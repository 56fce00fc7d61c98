"""A recording that `aeolus run` was writing when it was killed with SIGKILL opens in
the standard Python MCAP reader: its summary, and every message the summary indexes."""

import os
import pathlib
import signal
import subprocess
import time

import pytest
from mcap.reader import make_reader

REPO = pathlib.Path(__file__).resolve().parents[3]


def aeolus_binary() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("AEOLUS_BIN", REPO / "target" / "release" / "aeolus"))
    if not path.exists():
        pytest.skip(f"no aeolus binary at {path} (build it with cargo build --release)")
    return path


def summary_of(path: pathlib.Path):
    """The summary the standard reader finds, or None while it finds none."""
    try:
        with open(path, "rb") as f:
            return make_reader(f).get_summary()
    except Exception:
        return None


def test_a_killed_run_leaves_a_file_the_standard_reader_opens(tmp_path):
    out = tmp_path / "killed.mcap"
    child = subprocess.Popen(
        [str(aeolus_binary()), "run", "--duration", "3600", "--quiet", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 120
        while True:
            summary = summary_of(out)
            if summary is not None and len(summary.chunk_indexes) >= 2:
                break
            assert time.monotonic() < deadline, "no two chunks on disk after 2 minutes"
            time.sleep(0.05)
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()
    with open(out, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        messages = list(reader.iter_messages())
    topics = {c.topic for c in summary.channels.values()}
    assert {"/tf", "/scene", "/vessels/ego/state"} <= topics
    assert len(messages) == summary.statistics.message_count > 0
    times = [m.log_time for _, channel, m in messages if channel.topic == "/tf"]
    assert times == sorted(times) and times[0] == 0
