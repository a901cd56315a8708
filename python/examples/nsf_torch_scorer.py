"""The NSF's PyTorch model (``training/nsf/model.py``) as the engine's scorer, with no ONNX
export in between, checked against the ONNX path.

    python python/examples/nsf_torch_scorer.py [INSTANCE.vrp] [ITERATIONS]

Needs ``torch``, ``onnx`` and ``onnxruntime`` besides the package. The weights are the shipped
model's (``models/nsf-sisr``), read from its ONNX graphs into the PyTorch module, so this is
the network ``nrr --scorer nsf`` runs. The script checks two things:

1. every call: the PyTorch scores equal the shipped ONNX graphs' run by ONNX Runtime on the
   same inputs (to 1e-4);
2. the whole run: the Python scorer and the Rust NSF scorer (``--scorer nsf``, tract) give
   the same routes for the same seed and iterations.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort
import torch
from onnx import numpy_helper

import nrr

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "training"))
from nsf.model import Nsf  # noqa: E402  (the training code's own module)

MODEL = REPO / "models" / "nsf-sisr"


def load_torch_nsf(prefix: Path) -> Nsf:
    """The PyTorch NSF with the weights of the exported ONNX graphs ``prefix-*.onnx``."""
    meta = json.loads(prefix.with_suffix(".json").read_text())
    arch = meta["architecture"]
    config = dict(arch, node_features=len(meta["features"]["node"]),
                  sg_features=len(meta["features"]["sg"]))
    norm = meta["normalisation"]
    model = Nsf(config, norm["sg_mean"], norm["sg_std"])
    weights = {}
    for part, module in (("encoder", model.encoder), ("head", model.head)):
        graph = onnx.load(str(prefix.parent / meta["files"][part])).graph
        tensors = {t.name: torch.from_numpy(numpy_helper.to_array(t).copy()) for t in graph.initializer}
        # The neighbour weights (bias-free linear layers) were exported as MatMul operands,
        # transposed and unnamed, in layer order.
        matmuls = sorted((n for n in tensors if n.startswith("onnx::MatMul")),
                         key=lambda n: int(n.rsplit("_", 1)[1]))
        for i, name in enumerate(matmuls):
            tensors[f"nbr_w.{i}.weight"] = tensors.pop(name).T.contiguous()
        weights.update({f"{part}.{k}": v for k, v in tensors.items()})
    model.load_state_dict(weights)
    return model.eval()


class TorchNsf:
    """A Python scorer: the PyTorch NSF on the inputs the engine hands over."""

    name = "torch-nsf"
    needs_features = True

    def __init__(self, model: Nsf, k: int, prefix: Path):
        self.model, self.k = model, k
        self.embeddings = None
        files = json.loads(prefix.with_suffix(".json").read_text())["files"]
        self.onnx_encoder = ort.InferenceSession(str(prefix.parent / files["encoder"]))
        self.onnx_head = ort.InferenceSession(str(prefix.parent / files["head"]))
        self.largest_difference = 0.0
        self.calls = 0
        self.seconds = 0.0

    def score(self, state, subgraphs):
        t = time.perf_counter()
        if self.embeddings is None:  # node embeddings depend on the instance only
            node_feat, knn = state.node_graph(self.k)
            with torch.no_grad():
                self.embeddings = self.model.encoder(torch.from_numpy(node_feat),
                                                     torch.from_numpy(knn))
            self.onnx_embeddings = self.onnx_encoder.run(None, {"node_feat": node_feat, "knn": knn})[0]
        inputs = (subgraphs.members, subgraphs.mask, subgraphs.features)
        with torch.no_grad():
            scores = self.model.head(self.embeddings, *map(torch.from_numpy, inputs)).numpy()
        self.seconds += time.perf_counter() - t
        reference = self.onnx_head.run(None, dict(zip(
            ["node_emb", "members", "mask", "sg_feat"], (self.onnx_embeddings, *inputs))))[0]
        self.largest_difference = max(self.largest_difference, float(np.max(np.abs(scores - reference))))
        self.calls += 1
        return scores.astype(np.float64)


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else str(REPO / "data" / "X-n101-k25.vrp")
    iterations = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    instance = nrr.read_vrp(path)
    nsf = ["search.scorer.kind=nsf", f"search.scorer.model={MODEL}"]
    k = json.loads(MODEL.with_suffix(".json").read_text())["architecture"]["k"]
    scorer = TorchNsf(load_torch_nsf(MODEL), k, MODEL)
    ours = nrr.solve(instance, set=nsf, iterations=iterations, time=3600, seed=1, scorer=scorer)
    rust = nrr.solve(instance, set=nsf, iterations=iterations, time=3600, seed=1)
    print(f"{instance.name}: {iterations} iterations, seed 1")
    print(f"  PyTorch scorer : cost {ours.cost:.0f}, {ours.stats['seconds']:.2f} s, "
          f"{scorer.calls} calls, {scorer.seconds:.2f} s in PyTorch")
    print(f"  Rust NSF (tract): cost {rust.cost:.0f}, {rust.stats['seconds']:.2f} s")
    print(f"  largest |PyTorch - ONNX Runtime| score difference: {scorer.largest_difference:.2e}")
    assert scorer.calls == iterations
    assert scorer.largest_difference < 1e-4, "the PyTorch scores differ from the ONNX graphs'"
    assert ours.routes == rust.routes, "the PyTorch and the Rust NSF runs differ"
    print("  same routes as the Rust NSF scorer: yes")


if __name__ == "__main__":
    main()
