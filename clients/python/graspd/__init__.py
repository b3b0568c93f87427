"""graspd — Python client for the graspd experiment server (standard library only).

Talks newline-delimited JSON-RPC 2.0 over TCP or a Unix socket (see proto/README.md).
NumPy is used when installed, for bulk arrays (clouds, descriptor matrices); without it the
same calls return plain lists.

    from graspd import Client
    with Client(data_dir="/srv/graspd") as c:
        can = c.submit_object(type="model", source="can")
        job = c.start_sweep(objects=[{"object": can["id"], "points_per_pose": 5}])
        c.wait(job, on_progress=lambda s: print(s["done"], "/", s["total"]))
        for record in c.results(job):
            print(record["outcome"])
"""

from .client import Client, RpcError, ConnectionLost, decode_float32, encode_float32

__all__ = ["Client", "RpcError", "ConnectionLost", "decode_float32", "encode_float32"]
__version__ = "0.1.0"
