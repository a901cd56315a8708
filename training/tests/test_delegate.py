"""The delegate pipeline on synthetic records: loading, the split, the metrics, and an ONNX
export that gives scikit-learn's scores."""

import numpy as np
import onnxruntime as ort
import pytest
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from delegate import data
from delegate.export import to_onnx
from delegate.metrics import ranking


def write_records(folder, name, calls=20, per_call=8, seed=0):
    rng = np.random.default_rng(seed)
    rows = calls * per_call
    x = rng.random((rows, len(data.FEATURES))).astype(np.float32)
    since = x[:, data.FEATURES.index("since_tried")]
    sg_cost = rng.uniform(1e4, 2e4, rows)
    gain = np.where(rng.random(rows) < 0.3, 0.0, since * sg_cost * 1e-3 * rng.uniform(0.5, 1.5, rows))
    np.savez(folder / f"{name}.npz", sg_feat=x, gain=gain, sg_cost=sg_cost,
             customers=np.full(rows, 200), group=np.repeat(np.arange(calls), per_call),
             iteration=np.repeat(np.arange(calls), per_call), candidates=np.full(rows, 30),
             meta=np.array([1000, 50, 1]))


def test_load_split_and_metrics(tmp_path):
    for i in range(5):
        write_records(tmp_path, f"inst{i}", seed=i)
    records = data.load(tmp_path)
    assert records.x.shape == (5 * 160, len(data.FEATURES))
    assert len(np.unique(records.group)) == 5 * 20, "groups are unique across instances"
    train, val = data.split_by_instance(records, 0.2, 0)
    assert len(np.unique(val.instance)) == 1 and len(np.unique(train.instance)) == 4
    t = records.target()
    assert (t >= 0).all()
    perfect = ranking(t, t, records.group)
    assert perfect["spearman"] == pytest.approx(1.0) and perfect["capture_quarter"] == pytest.approx(1.0)
    worst = ranking(-t, t, records.group)
    assert worst["spearman"] < -0.5 and worst["capture_quarter"] < 0.5
    with pytest.raises(FileNotFoundError):
        data.load(tmp_path / "none")


def test_onnx_export_matches_scikit_learn(tmp_path):
    write_records(tmp_path, "a")
    records = data.load(tmp_path)
    model = make_pipeline(StandardScaler(), MLPRegressor(hidden_layer_sizes=(16,), max_iter=200, random_state=0))
    model.fit(records.x, records.target())
    onx = to_onnx(model)
    ops = {n.op_type for n in onx.graph.node}
    assert ops <= {"Sub", "Div", "MatMul", "Add", "Relu", "Reshape", "Identity", "Cast"}, ops
    session = ort.InferenceSession(onx.SerializeToString(), providers=["CPUExecutionProvider"])
    got = session.run(["score"], {"sg_feat": records.x})[0]
    assert got.shape == (len(records.x),)
    np.testing.assert_allclose(got, model.predict(records.x), atol=1e-4)
