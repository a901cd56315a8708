"""Exports a trained delegate run to `models/delegate-<name>.{onnx,json}` and a parity file.

    python -m delegate.export --run delegate-r1 --name sisr

The graph: `sg_feat f32 [sgs, 15]` (raw features; the standardisation is inside) →
`score f32 [sgs]`. Standard ONNX operators only (Sub, Div, MatMul, Add, Relu, Reshape), so
tract runs it. The export is checked against scikit-learn on the validation records with
onnxruntime (exits 1 on a mismatch); `-parity.json` keeps rows and scores for the Rust test.
"""

import argparse
import json
import pickle
import sys
from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort
from onnx import helper, TensorProto
from skl2onnx import convert_sklearn
from skl2onnx.common.data_types import FloatTensorType
from sklearn.preprocessing import StandardScaler

from . import data
from .train import RUNS

MODELS = Path(__file__).resolve().parents[2] / "models"


def to_onnx(model):
    """The pipeline as an ONNX model with input `sg_feat` and output `score [sgs]`."""
    onx = convert_sklearn(
        model,
        initial_types=[("sg_feat", FloatTensorType([None, len(data.FEATURES)]))],
        options={StandardScaler: {"div": "div"}},
        target_opset=17,
    )
    graph = onx.graph
    (out,) = graph.output
    shape = helper.make_tensor("score_shape", TensorProto.INT64, [1], [-1])
    graph.initializer.append(shape)
    graph.node.append(helper.make_node("Reshape", [out.name, "score_shape"], ["score"]))
    graph.output.remove(out)
    graph.output.append(helper.make_tensor_value_info("score", TensorProto.FLOAT, ["sgs"]))
    graph.input[0].type.tensor_type.shape.dim[0].dim_param = "sgs"
    onnx.checker.check_model(onx)
    return onx


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True)
    ap.add_argument("--name", required=True, help="models/delegate-<name>")
    ap.add_argument("--recreate", default="sisr", help="the recreate step the records were made with")
    args = ap.parse_args(argv)
    run = RUNS / args.run
    with open(run / "model.pkl", "rb") as f:
        model = pickle.load(f)
    metrics = json.loads((run / "metrics.json").read_text())
    onx = to_onnx(model)
    stem = f"delegate-{args.name}"
    (MODELS / f"{stem}.onnx").write_bytes(onx.SerializeToString())

    records = data.load(metrics["data"])
    _, val = data.split_by_instance(records, metrics["config"]["val_share"], metrics["config"]["seed"])
    session = ort.InferenceSession(str(MODELS / f"{stem}.onnx"), providers=["CPUExecutionProvider"])
    onnx_scores = session.run(["score"], {"sg_feat": val.x})[0]
    sk_scores = model.predict(val.x).astype(np.float32)
    err = float(np.max(np.abs(onnx_scores - sk_scores)))
    if err > 1e-4:
        print(f"ONNX and scikit-learn disagree by {err}", file=sys.stderr)
        sys.exit(1)
    rows = val.x[:: max(1, len(val.x) // 64)][:64]
    parity = {"sg_feat": rows.tolist(), "score": model.predict(rows).tolist()}
    (MODELS / f"{stem}-parity.json").write_text(json.dumps(parity) + "\n")
    meta = {
        "name": args.name,
        "kind": "delegate",
        "recreate": args.recreate,
        "file": f"{stem}.onnx",
        "features": data.FEATURES,
        "target": "ln(1 + 1000 * max(gain, 0) * cost_ratio / SG cost before): per mille of the solution cost per customer, per customer recreated",
        "architecture": {
            "model": "StandardScaler + MLPRegressor (ReLU)",
            "hidden": metrics["config"]["hidden"],
            "alpha": metrics["config"]["alpha"],
        },
        "training": {
            "run": args.run,
            "data": metrics["data"],
            "train_records": metrics["train_records"],
            "val_records": metrics["val_records"],
            "train_instances": metrics["train_instances"],
            "val_instances": metrics["val_instances"],
            "seconds": metrics["seconds"],
        },
        "validation": {**metrics["val"], "mae": metrics["mae"], "baselines": metrics["baselines"],
                       "onnx_max_abs_error": err},
        "tensors": {
            "inputs": [{"name": "sg_feat", "dtype": "float32", "shape": ["sgs", len(data.FEATURES)]}],
            "outputs": [{"name": "score", "dtype": "float32", "shape": ["sgs"]}],
        },
    }
    (MODELS / f"{stem}.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"{stem}: validation spearman {metrics['val']['spearman']:.3f}, "
          f"capture@quarter {metrics['val']['capture_quarter']:.3f}, ONNX max error {err:.2e}")


if __name__ == "__main__":
    main()
