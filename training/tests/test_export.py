"""ONNX export parity: the exported encoder/decoder graphs, driven step by step
from numpy + onnxruntime, must reproduce the PyTorch greedy tours exactly.

    cd training && .venv/bin/python -m pytest tests -q      (or: .venv/bin/python tests/test_export.py)

Also checks every committed models/pomo-<name>-parity.json fixture against its
exported graphs.
"""

import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import torch

HERE = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(HERE))
from export import check_parity, export_graphs, parity_instances  # noqa: E402
from nrr_train import data as D  # noqa: E402
from nrr_train.model import PomoCVRP  # noqa: E402
from nrr_train.onnx_rollout import greedy_rollout_onnx, make_sessions  # noqa: E402

MODELS = HERE.parent / "models"
torch.set_num_threads(1)


def test_random_model_parity():
    torch.manual_seed(0)
    model = PomoCVRP(dim=32, layers=2).eval()
    with tempfile.TemporaryDirectory() as tmp:
        enc, dec = Path(tmp) / "enc.onnx", Path(tmp) / "dec.onnx"
        export_graphs(model, enc, dec)
        rng = np.random.default_rng(11)
        for inst in (parity_instances(20), D.concat([D.generate_mixed(rng, 2, 37), D.generate_uniform(rng, 1, 37)])):
            r = check_parity(model, enc, dec, inst)
            assert r["tours_equal"] == r["tours_total"], r
            assert r["max_cost_diff"] < 1e-4, r


def _fixtures():
    return sorted(MODELS.glob("pomo-*-parity.json"))


def test_committed_fixtures():
    for fx in _fixtures():
        name = fx.name[len("pomo-"):-len("-parity.json")]
        enc, dec = MODELS / f"pomo-{name}-encoder.onnx", MODELS / f"pomo-{name}-decoder.onnx"
        assert enc.exists() and dec.exists(), name
        meta = json.loads((MODELS / f"pomo-{name}.json").read_text())
        assert meta["tensors"]["decoder"]["outputs"][0]["name"] == "log_probs"
        data = json.loads(fx.read_text())
        s_enc, s_dec = make_sessions(enc, dec)
        for inst in data["instances"]:
            _, tours, _ = greedy_rollout_onnx(
                s_enc, s_dec, np.array([inst["depot"]], np.float32), np.array([inst["customers"]], np.float32),
                np.array([inst["demand"]]), np.array([inst["capacity"]]))
            assert tours[0] == inst["tours"], name


if __name__ == "__main__":
    test_random_model_parity()
    print("ok test_random_model_parity")
    test_committed_fixtures()
    print("ok test_committed_fixtures", [f.name for f in _fixtures()])
