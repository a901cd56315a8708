"""NSF pipeline on synthetic `nrr sg-data` files: training runs, metrics are sane, the ONNX
export reproduces the PyTorch scores (onnxruntime), and the committed parity fixture matches
the committed graphs.

    training/.venv/bin/python -m pytest training/tests/test_nsf.py -q
"""

import json
import shutil
import tempfile
import uuid
from pathlib import Path

import numpy as np
import pytest
import onnxruntime as ort
import torch

from nsf import evaluate, export, train
from nsf.data import DRIVES, NODE_FEATURES, SG_FEATURES, load_folder
from nsf.train import capture, spearman

MODELS = Path(__file__).resolve().parents[2] / "models"
torch.set_num_threads(1)


def fake_npz(path, rng, nodes=80, k=25, groups=3, sgs=20, drive=None, recreate=None):
    members, offsets, feats, gain = [], [0], [], []
    for _ in range(groups * sgs):
        m = rng.choice(np.arange(1, nodes), size=rng.integers(5, 15), replace=False)
        members.extend(m)
        offsets.append(len(members))
        f = rng.random(len(SG_FEATURES)).astype(np.float32)
        feats.append(f)
        gain.append(max(0.0, 3 * f[SG_FEATURES.index("rho_z")] - 1 + 0.1 * rng.standard_normal()))
    n = groups * sgs
    np.savez(path, node_feat=rng.random((nodes, len(NODE_FEATURES))).astype(np.float32),
             knn=rng.integers(1, nodes, size=(nodes, k)), sg_feat=np.stack(feats),
             group=np.repeat(np.arange(groups), sgs), iteration=np.repeat(np.arange(groups), sgs),
             members=np.array(members, dtype=np.int64), offsets=np.array(offsets, dtype=np.int64),
             gain=np.array(gain), cost_per_customer=np.ones(n), sg_cost=np.ones(n),
             inner_score=rng.random(n),
             meta=np.array([nodes - 1, 50, 1] + ([] if drive is None else [drive])
                           + ([] if recreate is None else [recreate])))


def test_metrics():
    y = np.array([5.0, 4.0, 0.0, 0.0])
    assert capture(np.array([1.0, 2.0, 0.0, -1.0]), y, 2) == 1.0
    assert capture(np.array([0.0, 0.0, 1.0, 2.0]), y, 2) == 0.0
    assert abs(spearman(np.arange(5.0), np.arange(5.0)) - 1.0) < 1e-12


def test_one_recreate_step_per_folder():
    rng = np.random.default_rng(1)
    with tempfile.TemporaryDirectory() as tmp:
        fake_npz(f"{tmp}/a.npz", rng, drive=0, recreate=1)
        fake_npz(f"{tmp}/b.npz", rng, drive=0, recreate=1)
        assert [d.recreate for d in load_folder(tmp)] == ["pomo", "pomo"]
        fake_npz(f"{tmp}/c.npz", rng, drive=0)  # no code: SISR labels
        with pytest.raises(SystemExit, match="sisr"):
            load_folder(tmp)


def test_train_and_export_parity():
    rng = np.random.default_rng(0)
    run = f"pytest-{uuid.uuid4().hex[:8]}"
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(5):  # drive codes 0, 1, 2, 0 and none (data made before `--drive`)
            fake_npz(f"{tmp}/inst{i}.npz", rng, drive=i % 3 if i < 4 else None)
        data = load_folder(tmp)
        assert [d.drive for d in data] == ["random", "potential", "nsf", "random", "potential"]
        train.main(["--data", tmp, "--run", run, "--epochs", "2", "--dim", "16",
                    "--layers", "2", "--hidden", "16", "--device", "cpu"])
        out = Path(tmp) / "models"
        try:
            best = json.loads((Path(train.RUNS) / run / "metrics.json").read_text())["best"]
            assert len(best["by_drive"]) == 1 and set(best["by_drive"]) <= set(DRIVES)
            assert best["by_drive"][next(iter(best["by_drive"]))]["groups"] == best["groups"]
            export.main(["--run", run, "--name", "t", "--out", str(out)])
            assert json.loads((out / "nsf-t.json").read_text())["recreate"] == "sisr"
        finally:
            shutil.rmtree(Path(train.RUNS) / run, ignore_errors=True)
        check_fixture(out, "t")
        # The export ranks the same SGs through onnxruntime, per drive: 3 groups per file.
        res = evaluate.main(["--model", str(out / "nsf-t"), "--data", tmp])
        assert res["all"]["groups"] == 15 and res["random"]["groups"] == 6
        assert res["nsf"]["groups"] == 3 and res["potential"]["groups"] == 6
        assert -1.0 <= res["all"]["spearman"] <= 1.0


def check_fixture(folder: Path, name: str):
    meta = json.loads((folder / f"nsf-{name}.json").read_text())
    assert meta["features"]["node"] == NODE_FEATURES and meta["features"]["sg"] == SG_FEATURES
    case = json.loads((folder / f"nsf-{name}-parity.json").read_text())
    enc = ort.InferenceSession(str(folder / meta["files"]["encoder"]))
    head = ort.InferenceSession(str(folder / meta["files"]["head"]))
    nf = np.array(case["node_feat"], dtype=np.float32).reshape(case["nodes"], -1)
    knn = np.array(case["knn"], dtype=np.int64).reshape(case["nodes"], case["k"])
    (emb,) = enc.run(None, {"node_feat": nf, "knn": knn})
    shape = (case["sgs"], case["width"])
    (score,) = head.run(None, {
        "node_emb": emb,
        "members": np.array(case["members"], dtype=np.int64).reshape(shape),
        "mask": np.array(case["mask"], dtype=np.float32).reshape(shape),
        "sg_feat": np.array(case["sg_feat"], dtype=np.float32).reshape(case["sgs"], -1)})
    np.testing.assert_allclose(score, case["score"], rtol=1e-4, atol=1e-4)


def test_committed_model_parity():
    for name in ("sisr", "pomo"):
        if (MODELS / f"nsf-{name}.json").exists():
            check_fixture(MODELS, name)
