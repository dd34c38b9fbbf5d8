"""Scenario.from_toml reads through the one scenario-file reader of the core, so it inherits its
bounds: a device, a pipe or a file over 4 MB is refused with a message before anything is read
(issue 17: `Scenario.from_toml("/dev/zero")` used to grow until out of memory)."""

import os

import pytest

import avalanche_simsol as av


def test_a_device_is_refused_before_it_is_read():
    with pytest.raises(OSError, match="cannot read /dev/zero: it is not a regular file"):
        av.Scenario.from_toml("/dev/zero")


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "scenario.toml"
    os.mkfifo(fifo)
    with pytest.raises(OSError, match="not a regular file"):
        av.Scenario.from_toml(fifo)


def test_a_scenario_file_over_4_mb_is_refused(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (5 << 20))
    with pytest.raises(OSError, match=r"it has 5 MB, more than a scenario file may have \(4 MB\)"):
        av.Scenario.from_toml(big)
