"""The graspd JSON-RPC client: one connection, blocking calls, job helpers."""

import array
import base64
import binascii
import json
import os
import socket
import sys
import time
import warnings

try:  # optional: bulk arrays become numpy arrays when numpy is installed
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the machine
    _np = None

FINISHED = ("succeeded", "failed", "cancelled")


class RpcError(Exception):
    """The server answered with a JSON-RPC error (code, message, data)."""

    def __init__(self, code, message, data=None):
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message
        self.data = data


class ConnectionLost(Exception):
    """The connection could not be opened, or broke, or timed out."""


def encode_float32(values):
    """Little-endian float32 base64 of a flat sequence (or a numpy array of any shape)."""
    if _np is not None and isinstance(values, _np.ndarray):
        return base64.b64encode(_np.ascontiguousarray(values, dtype="<f4").tobytes()).decode("ascii")
    packed = array.array("f", (float(v) for v in values))
    if sys.byteorder != "little":
        packed.byteswap()
    return base64.b64encode(packed.tobytes()).decode("ascii")


# A member named *_base64 whose value is at least this long is cut out of the line before
# json.loads and decoded straight from the line's bytes (see _loads).
_SPLICE_BYTES = 1 << 16
_SPLICE_KEY = b'_base64":"'


def _loads(line):
    """One message (bytes or bytearray) as json.loads reads it, faster when it carries large
    base64 members (descriptor matrices, clouds): json.loads would decode the whole line to a
    str and copy each member out of it again, hundreds of MB of fresh memory for a full frame's
    matrix. An unescaped `_base64":"` can only be a key followed by a string (a quote inside a
    JSON string is escaped); the value ends at the next quote (base64 has none). A value of
    printable ASCII without a backslash is exactly what json.loads would make of it; anything
    else (an escape, a control character, a non-ASCII byte), or placeholders (named with a
    per-call nonce) that do not come back exactly once each, falls back to json.loads of the
    whole line."""
    if len(line) < _SPLICE_BYTES:
        return json.loads(line)
    view = memoryview(line)
    nonce = os.urandom(6).hex()
    pieces, values, start = [], [], 0
    at = line.find(_SPLICE_KEY)
    while at >= 0:
        begin = at + len(_SPLICE_KEY)
        end = line.find(b'"', begin)
        if end < 0:
            break
        if end - begin >= _SPLICE_BYTES:
            try:
                value = str(view[begin:end], "ascii")
            except UnicodeDecodeError:
                return json.loads(line)
            if "\\" in value or not value.isprintable():
                return json.loads(line)
            pieces += [view[start:begin], ("@%s-%d" % (nonce, len(values))).encode()]
            values.append(value)
            start = end
        at = line.find(_SPLICE_KEY, end)
    if not values:
        return json.loads(line)
    pieces.append(view[start:])
    message = json.loads(b"".join(pieces))
    used = []
    _restore_spliced(message, "@%s-" % nonce, values, used)
    if sorted(used) != list(range(len(values))):
        return json.loads(line)
    return message


def _restore_spliced(node, prefix, values, used):
    """Puts each spliced value back where its placeholder (prefix + N) stands."""
    if isinstance(node, dict):
        items = list(node.items())
    elif isinstance(node, list):
        items = list(enumerate(node))
    else:
        return
    for key, value in items:
        if isinstance(value, str):
            number = value[len(prefix):]
            if value.startswith(prefix) and number.isascii() and number.isdigit() and \
                    int(number) < len(values):
                used.append(int(number))
                node[key] = values[int(number)]
        else:
            _restore_spliced(value, prefix, values, used)


def _strict_b64decode(text):
    """base64 that rejects anything outside the alphabet and its padding. Python 3.11 on
    (binascii's strict mode) also refuses padding where none belongs ("AAAA="), which
    b64decode(validate=True) on older Pythons lets through; graspd never sends it."""
    try:
        # Checked in C (Python 3.11 on): a 37 MB descriptor answer in 0.09 s instead of 0.17 s.
        return binascii.a2b_base64(text, strict_mode=True)
    except TypeError:  # an older Python, without strict_mode
        return base64.b64decode(text, validate=True)


def decode_float32(text, shape=None, use_numpy=True):
    """The floats of a base64 float32 string: a numpy array (reshaped) or a list of rows."""
    raw = _strict_b64decode(text)
    if use_numpy and _np is not None:
        values = _np.frombuffer(raw, dtype="<f4").copy()
        return values.reshape(shape) if shape else values
    packed = array.array("f")
    packed.frombytes(raw)
    if sys.byteorder != "little":
        packed.byteswap()
    values = packed.tolist()
    if shape and len(shape) == 2:
        rows, cols = shape
        return [values[r * cols:(r + 1) * cols] for r in range(rows)]
    return values


def _flatten(points):
    """[[x, y, z], …], a flat list or a numpy array → flat list of floats."""
    if _np is not None and isinstance(points, _np.ndarray):
        return points.reshape(-1)
    flat = []
    for p in points:
        if isinstance(p, (list, tuple)):
            flat.extend(p)
        elif _np is not None and isinstance(p, _np.ndarray):  # a row of an n × 3 array
            flat.extend(p.reshape(-1).tolist())
        else:
            flat.append(p)
    return flat


def _candidate_params(points, coordinates, angles_deg):
    """The points of descriptor.compute, grasp.plan and grasp.execute as JSON: point indices
    (a list or a NumPy array), x, y, z per point, rolls; only those given."""
    params = {}
    if points is not None:
        params["points"] = [int(p) for p in points]
    if coordinates is not None:
        params["coordinates"] = [float(v) for v in _flatten(coordinates)]
    if angles_deg is not None:
        params["angles_deg"] = [float(a) for a in angles_deg]
    return params


class Client:
    """One connection to graspd. Not thread-safe: use one Client per thread.

    endpoint: "HOST:PORT", "tcp://HOST:PORT" or "unix:PATH"; or data_dir, to read the
    server's DATA_DIR/server.json; default $GRASPD_CONNECT or 127.0.0.1:7350.
    """

    def __init__(self, endpoint=None, data_dir=None, token=None, timeout=120.0, use_numpy=True):
        if endpoint is None and data_dir is not None:
            endpoint = self.endpoint_from_data_dir(data_dir)
        endpoint = endpoint or os.environ.get("GRASPD_CONNECT", "127.0.0.1:7350")
        self.use_numpy = use_numpy and _np is not None
        self._next_id = 1
        self._buffer = bytearray()
        self.notifications = []  # job.progress etc. that arrived while waiting for a response
        try:
            if endpoint.startswith("unix:"):
                self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self._sock.settimeout(timeout)
                self._sock.connect(endpoint[5:])
            else:
                host, _, port = endpoint.replace("tcp://", "").rpartition(":")
                self._sock = socket.create_connection((host.strip("[]"), int(port)), timeout=timeout)
                self._sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        except (OSError, ValueError) as e:
            raise ConnectionLost(f"cannot connect to {endpoint}: {e}") from e
        token = token or os.environ.get("GRASPD_TOKEN")
        if token:
            self.call("session.auth", token=token)

    @staticmethod
    def endpoint_from_data_dir(data_dir):
        with open(os.path.join(data_dir, "server.json"), encoding="utf-8") as f:
            info = json.load(f)
        return info["tcp"] if info.get("tcp") else "unix:" + info["unix"]

    # --- plumbing -----------------------------------------------------------------------
    def close(self):
        self._sock.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _read_message(self, timeout=None):
        if timeout is not None:
            self._sock.settimeout(timeout)
        # Only new bytes are searched for the newline: a 100 MB answer arrives in ~100 chunks.
        end = self._buffer.find(b"\n")
        while end < 0:
            try:
                chunk = self._sock.recv(1 << 22)
            except socket.timeout:
                return None
            except OSError as e:
                raise ConnectionLost(str(e)) from e
            if not chunk:
                raise ConnectionLost("the server closed the connection")
            at = chunk.find(b"\n")
            if at >= 0:
                end = len(self._buffer) + at
            self._buffer += chunk
        if end == len(self._buffer) - 1:  # the usual case: the buffer holds this line alone
            line, self._buffer = self._buffer, bytearray()
        else:
            line = self._buffer[:end]
            del self._buffer[:end + 1]
        return _loads(line)

    def call(self, method, /, **params):
        """Sends one request and returns its result; raises RpcError or ConnectionLost.
        `method` is positional-only, so a parameter of that name (descriptor.compute's
        method="shot") passes through to the server."""
        request_id = self._next_id
        self._next_id += 1
        message = {"jsonrpc": "2.0", "id": request_id, "method": method, "params": params}
        try:
            self._sock.sendall((json.dumps(message) + "\n").encode("utf-8"))
        except OSError as e:
            raise ConnectionLost(str(e)) from e
        while True:
            response = self._read_message()
            if response is None:
                raise ConnectionLost(f"no answer to {method}")
            if "id" not in response:
                self.notifications.append(response)
                continue
            if response["id"] not in (request_id, None):
                continue
            if "error" in response:
                e = response["error"]
                raise RpcError(e.get("code"), e.get("message"), e.get("data"))
            return response["result"]

    def next_notification(self, timeout):
        """A queued or newly arriving notification, or None after `timeout` seconds."""
        if self.notifications:
            return self.notifications.pop(0)
        try:
            return self._read_message(timeout)
        finally:
            self._sock.settimeout(None)

    # --- server ---------------------------------------------------------------------------
    def info(self):
        return self.call("server.info")

    def health(self):
        return self.call("server.health")

    def discover(self):
        return self.call("rpc.discover")

    def parameters(self, method):
        """The parameters `method` takes, as the server defines them (rpc.discover): a dict from
        each name to {"description", "schema", "default" (when it has one), "required"}. The
        request tables that define them are the ones graspd's and graspctl's flags come from,
        so a script can show or check the same names, ranges and defaults."""
        if not hasattr(self, "_methods"):
            self._methods = {m["name"]: m for m in self.discover()["methods"]}
        if method not in self._methods:
            raise KeyError(f"the server has no method {method!r}")
        out = {}
        for p in self._methods[method].get("params", []):
            entry = {"description": p.get("description", ""), "schema": p.get("schema", {}),
                     "required": p.get("required", False)}
            if "default" in p.get("schema", {}):
                entry["default"] = p["schema"]["default"]
            out[p["name"]] = entry
        return out

    # --- objects --------------------------------------------------------------------------
    def submit_object(self, **spec):
        """object.submit: type="model" (source=…), "mesh", "primitive" or "cloud"."""
        return self.call("object.submit", **spec)

    def submit_cloud(self, points, normals=None, name=None, **extra):
        """A point cloud from [[x, y, z], …] or an n × 3 numpy array (sent as base64)."""
        spec = {"type": "cloud", "points_base64": encode_float32(_flatten(points)), **extra}
        if normals is not None:
            spec["normals_base64"] = encode_float32(_flatten(normals))
        if name:
            spec["name"] = name
        return self.call("object.submit", **spec)

    def objects(self):
        return self.call("object.list")["objects"]

    def get_object(self, object_id):
        return self.call("object.get", object=object_id)

    def delete_object(self, object_id):
        return self.call("object.delete", object=object_id)

    def capture(self, object_id, **options):
        """cloud.capture; with return_points="base64" the result gains "xyz" (n × 3)."""
        result = self.call("cloud.capture", object=object_id, **options)
        if "points_base64" in result:
            result["xyz"] = decode_float32(result["points_base64"], (result["points"], 3), self.use_numpy)
        return result

    def descriptors(self, object_id, points=None, coordinates=None, **options):
        """descriptor.compute; returns (matrix count × dim, full result). Invalid rows are NaN.
        points="all" (or all_points=True) describes every point of the cloud."""
        params = dict(options, object=object_id)
        if isinstance(points, str) and points == "all":
            params["all_points"] = True
            points = None
        params.update(_candidate_params(points, coordinates, None))
        params.setdefault("format", "base64")
        result = self.call("descriptor.compute", **params)
        if "values_base64" in result:
            matrix = decode_float32(result["values_base64"], tuple(result["shape"]), self.use_numpy)
        else:
            rows = [[float("nan") if v is None else v for v in row] for row in result["values"]]
            matrix = _np.array(rows, dtype="f4") if self.use_numpy else rows
        return matrix, result

    # --- jobs -----------------------------------------------------------------------------
    @staticmethod
    def _started(answer):
        """A job start's id; its warnings (physics overrides that change no outcome) are
        issued as Python warnings (UserWarning), so a script sees them."""
        for text in answer.get("warnings", []):
            warnings.warn("graspd: " + text, stacklevel=3)
        return answer["job"]

    def start_sweep(self, **params):
        """sweep.start; returns the job id (a retry with the same client_key returns the same).
        parameters("sweep.start") lists what it takes, with the defaults the server applies."""
        return self._started(self.call("sweep.start", **params))

    def start_experiment(self, **params):
        """experiment.start (the paper's experiment as a job); returns the job id.
        parameters("experiment.start") lists what it takes, with the server's defaults."""
        return self._started(self.call("experiment.start", **params))

    def start_benchmark(self, **params):
        """benchmark.start (the closed-loop benchmark as a job); returns the job id.
        parameters("benchmark.start") lists what it takes: train, test or leave_one_out (or
        model, an id from models()), planners, rows, top_k, poses, candidate_points, ..."""
        return self._started(self.call("benchmark.start", **params))

    def benchmark_results(self, job):
        """benchmark.results of a finished benchmark: {results, report_dir, notes};
        results["planners"] maps each planner to its success_at_1 and success_at_k with their
        Wilson intervals, n_poses, plan_time_s and per_object; results["upper_bound"] is the
        best candidate's."""
        return self.call("benchmark.results", job=job)

    def experiment_results(self, job):
        """experiment.results of a finished experiment: {results, report_dir, models, notes};
        `results` is the report's results.json."""
        return self.call("experiment.results", job=job)

    def models(self):
        """model.list: every classifier a finished experiment trained."""
        return self.call("model.list")["models"]

    def plan(self, model, object_id, points=None, angles_deg=None, top_k=3, all_points=False,
             coordinates=None):
        """grasp.plan: a trained model's scores for candidate grasps (points × rolls) on a cloud
        object, and the best top_k as {point, angle_deg, score, position, approach}. `points` are
        file indices, as in descriptors() (a list or a NumPy array); `coordinates` x, y, z per
        candidate ([[x, y, z], …] or an n × 3 array: the nearest cloud point is used);
        all_points=True makes every point a candidate."""
        params = {"model": model, "object": object_id, "top_k": int(top_k),
                  **_candidate_params(points, coordinates, angles_deg)}
        if all_points:
            params["all_points"] = True
        return self.call("grasp.plan", **params)

    def execute(self, object_name, points=None, coordinates=None, angles_deg=None, pose=None,
                with_cloud=False, **params):
        """grasp.execute: a planner's own grasps executed as the benchmark executes its
        candidates, on `object_name` (as benchmark.start names objects) in its resting `pose`
        (default the first; the answer's `poses` lists them). `points` index the sensed cloud
        (a list or a NumPy array: a benchmark's candidates.csv cloud_index); `coordinates` x, y, z
        per grasp ([[x, y, z], …] or an n × 3 array: the nearest sensed point). Every point is
        tried at every roll of `angles_deg` (default 0). Returns {object, pose, poses,
        cloud_points, records}; with_cloud=True adds `points` and `normals` (n × 3, NumPy when
        available), the cloud the indices refer to."""
        params = {"object": object_name, **params,
                  **_candidate_params(points, coordinates, angles_deg)}
        if pose is not None:
            params["pose"] = pose
        if with_cloud:
            params["with_cloud"] = True
        out = self.call("grasp.execute", **params)
        for key in ("points", "normals"):
            if key + "_base64" in out:
                out[key] = decode_float32(out.pop(key + "_base64"), (out["cloud_points"], 3),
                                          self.use_numpy)
        return out

    def job_status(self, job):
        return self.call("job.status", job=job)

    def jobs(self, state=None):
        return self.call("job.list", **({"state": state} if state else {}))["jobs"]

    def cancel(self, job):
        return self.call("job.cancel", job=job)

    def results(self, job, page_size=1000):
        """Every attempt record of the job, in plan order (a generator over pages)."""
        offset = 0
        while offset is not None:
            page = self.call("job.results", job=job, offset=offset, limit=page_size)
            yield from page["records"]
            offset = page["next_offset"]

    def wait(self, job, on_progress=None, timeout=None):
        """Follows the job (job.progress notifications, status polls as a fallback) until it
        ends; returns its final status. Raises TimeoutError after `timeout` seconds."""
        deadline = None if timeout is None else time.monotonic() + timeout
        status = self.call("job.subscribe", job=job)
        while status["state"] not in FINISHED:
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"{job} still {status['state']} after {timeout} s")
            note = self.next_notification(1.0)
            if note and note.get("method") == "job.progress" and note["params"]["job"] == job:
                status = note["params"]
            elif note is None:
                status = self.job_status(job)
            if on_progress:
                on_progress(status)
        self.call("job.unsubscribe", job=job)
        return status
