"""Waiting for a running catena to have rows on disk, for the tests that
signal a run in the middle: a fixed sleep is too short under sanitizers or
a loaded machine (none flushed yet, or the signal handlers not yet set) and
needlessly long elsewhere."""
import time

import h5py


def rows_on_disk(path):
    """rows_written of a results file a running SWMR writer holds; 0 until it exists and has flushed"""
    try:
        with h5py.File(path, "r", swmr=True) as f:
            return int(f.attrs["rows_written"])
    except (OSError, KeyError):
        return 0


def wait_for_rows(proc, path, rows=1, timeout=300.0):
    """Returns once the run `proc` writing `path` has flushed `rows` rows, has ended, or `timeout` s passed"""
    deadline = time.monotonic() + timeout
    while proc.poll() is None and rows_on_disk(path) < rows and time.monotonic() < deadline:
        time.sleep(0.02)
