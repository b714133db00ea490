"""seacue imu info: --help, the JSON object (format, duration, rate, counts, rejected frames)
and the human summary, and errors for bad input."""

import json
import struct
from pathlib import Path

import pytest

from seacue.cli import main

DATA = Path(__file__).resolve().parents[1] / "data"


def test_help(capsys):
    for cmd in (["imu", "--help"], ["imu", "info", "--help"]):
        with pytest.raises(SystemExit) as exc:
            main(cmd)
        assert exc.value.code == 0
    assert "usage: seacue imu info" in capsys.readouterr().out


def test_info_json_for_the_vessel_cut(capsys):
    code = main(["imu", "info", str(DATA / "canboat_furuno-130842_cut.csv"), "--json"])
    res = json.loads(capsys.readouterr().out)  # exactly one JSON object on stdout
    assert code == 0
    assert res["format"] == "canboat-csv" and res["samples"] == 301
    assert res["has_acc"] is False and res["nan_counts"]["acc"] == 3 * 301
    assert res["duration_s"] == pytest.approx(29.9, abs=0.1)
    assert res["rate_hz"] == pytest.approx(10.0, rel=0.05)


def test_info_reports_rejected_frames(tmp_path, capsys):
    def frame(fid, d):
        b = bytes([0x55, fid]) + d
        return b + bytes([sum(b) & 0xFF])

    data = b"".join(frame(0x51, struct.pack("<4h", 0, 0, 2048, 0)) for _ in range(6))
    p = tmp_path / "cap.bin"
    p.write_bytes(data[:33] + b"\xff" + data[33:])  # garbage between frames 3 and 4
    assert main(["imu", "info", str(p), "--rate", "20", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["stats"]["resyncs"] == 1 and res["stats"]["skipped_bytes"] == 1
    assert res["samples"] == 6 and res["rate_hz"] == pytest.approx(20.0)
    assert main(["imu", "info", str(p), "--rate", "20"]) == 0
    out = capsys.readouterr().out
    assert "witmotion-bin, 6 samples over 0.250 s at 20.000 Hz median" in out
    assert "missing: gyro, euler" in out and "rejected_frames 0" in out


def test_info_errors(tmp_path, capsys):
    assert main(["imu", "info", str(DATA / "witmotion_app.csv")]) == 2
    assert "2 devices are interleaved" in capsys.readouterr().err
    assert main(["imu", "info", str(DATA / "witmotion_app.csv"), "--device", ":01"]) == 0
    capsys.readouterr()
    assert main(["imu", "info", str(tmp_path / "none.csv")]) == 2
    assert "no such file" in capsys.readouterr().err
