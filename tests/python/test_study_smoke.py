"""Smoke test of the study's SciPy driver (study/python/scipy_peers.py) on a tiny sweep."""

import json
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def test_scipy_peers_quick(tmp_path):
    out = tmp_path / "scipy.json"
    subprocess.run([sys.executable, os.path.join(ROOT, "study", "python", "scipy_peers.py"), "--quick",
                    "--scenarios", "fig4_stick", "--methods", "RK45,LSODA", "--out", str(out)],
                   check=True, cwd=ROOT)
    data = json.loads(out.read_text())
    assert {r["solver"] for r in data["runs"]} == {"scipy/RK45", "scipy/LSODA"}
    for r in data["runs"]:
        assert r["status"] == "ok", r["status"]
        assert len(r["y"]) == 101 and all(row is not None for row in r["y"])
        assert [e[0] for e in r["events"]] == ["x_switch"]
        assert abs(r["events"][0][1] - 6.61998574178401) < 1e-2
