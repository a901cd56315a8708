"""The NSF network: a GraphConv node encoder on the kNN graph (run once per instance) and an
SG head on pooled node embeddings plus meta features (run per iteration on all SGs)."""
from __future__ import annotations

import torch
from torch import nn


class NodeEncoder(nn.Module):
    """GraphConv (Morris et al.) layers h' = LN(h + ReLU(W1 h + W2 mean_{j in kNN(i)} h_j)).

    With a fixed K, the mean is the sum up to a constant; it keeps small instances whose
    neighbour lists repeat entries close to the others."""

    def __init__(self, fin: int, dim: int, layers: int):
        super().__init__()
        self.inp = nn.Linear(fin, dim)
        self.self_w = nn.ModuleList(nn.Linear(dim, dim) for _ in range(layers))
        self.nbr_w = nn.ModuleList(nn.Linear(dim, dim, bias=False) for _ in range(layers))
        self.norms = nn.ModuleList(nn.LayerNorm(dim) for _ in range(layers))

    def forward(self, node_feat: torch.Tensor, knn: torch.Tensor) -> torch.Tensor:
        h = self.inp(node_feat)
        for w_self, w_nbr, norm in zip(self.self_w, self.nbr_w, self.norms):
            m = h[knn].mean(dim=1)
            h = norm(h + torch.relu(w_self(h) + w_nbr(m)))
        return h


class SgHead(nn.Module):
    """Pools the SG members' embeddings (mean+max or sum+max), standardises the meta features
    (constants of the training set, baked into the graph) and maps both to a score."""

    def __init__(self, dim: int, n_meta: int, hidden: int, pooling: str, use_nodes: bool,
                 meta_mean, meta_std):
        super().__init__()
        self.pooling = pooling
        self.use_nodes = use_nodes
        self.register_buffer("meta_mean", torch.as_tensor(meta_mean, dtype=torch.float32))
        self.register_buffer("meta_std", torch.as_tensor(meta_std, dtype=torch.float32))
        self.meta = nn.Sequential(nn.Linear(n_meta, hidden), nn.ReLU(), nn.Linear(hidden, hidden),
                                  nn.ReLU())
        pooled = 2 * dim if use_nodes else 0
        self.out = nn.Sequential(nn.Linear(pooled + hidden, hidden), nn.ReLU(), nn.Dropout(0.1),
                                 nn.Linear(hidden, 1))

    def forward(self, node_emb, members, mask, sg_feat):
        f = self.meta((sg_feat - self.meta_mean) / self.meta_std)
        if self.use_nodes:
            e = node_emb[members]  # [B, L, D]
            m = mask.unsqueeze(-1)
            s = (e * m).sum(dim=1)
            if self.pooling == "meanmax":
                a = s / m.sum(dim=1).clamp(min=1.0)
            else:  # summax: a sum over ~100s of members, scaled to stay O(1)
                a = s / 100.0
            mx = (e + (m - 1.0) * 1e4).max(dim=1).values
            f = torch.cat([a, mx, f], dim=-1)
        return self.out(f).squeeze(-1)


class Nsf(nn.Module):
    def __init__(self, config: dict, meta_mean, meta_std):
        super().__init__()
        self.config = dict(config)
        self.encoder = NodeEncoder(config["node_features"], config["dim"], config["layers"])
        self.head = SgHead(config["dim"], config["sg_features"], config["hidden"],
                           config["pooling"], config["use_nodes"], meta_mean, meta_std)

    def forward(self, node_feat, knn, members, mask, sg_feat):
        return self.head(self.encoder(node_feat, knn), members, mask, sg_feat)
