"""Two Ray nodes on one machine (ray.cluster_utils.Cluster), one CPU each: a two-design sweep joins the cluster by
its address, and its trials run on both nodes (the node each trial ran on is in its row)."""

from __future__ import annotations

import pytest

from linkforge.sweep.config import load_sweep_config
from linkforge.sweep.pipeline import run_sweep
from tests.sweep.conftest import tiny_config


@pytest.fixture
def two_nodes():
    import ray
    from ray.cluster_utils import Cluster

    assert not ray.is_initialized()
    small = {"num_cpus": 1, "object_store_memory": 80 << 20}
    cluster = Cluster(initialize_head=True, head_node_args={**small, "include_dashboard": False})
    worker = cluster.add_node(**small)
    cluster.wait_for_nodes()
    try:
        yield cluster, {cluster.head_node.node_id, worker.node_id}
    finally:
        if ray.is_initialized():
            ray.shutdown()
        cluster.shutdown()


@pytest.mark.slow
def test_trials_run_on_both_nodes(tmp_path, two_nodes):
    import ray

    cluster, node_ids = two_nodes
    assert len(node_ids) == 2
    cfg = load_sweep_config(tiny_config(tmp_path, alphas=(25, 35), robots=1), address=cluster.address)
    res = run_sweep(cfg, tmp_path / "cluster")
    assert not ray.is_initialized()  # the sweep connected by the address and left again; the cluster stays up
    rows = res["rows"]
    assert [r["status"] for r in rows] == ["ok", "ok"]
    # one CPU per node and per trial, both trials submitted at once: each ran on its own node
    assert {r["node_id"] for r in rows} == node_ids
