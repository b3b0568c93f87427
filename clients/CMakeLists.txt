# clients — speak only proto: the C++ RPC client library, graspctl, graspd-load; the Python client.
