"""The Python client against a live graspd server (started here on an ephemeral port)."""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
import graspd  # noqa: E402
from graspd import Client, RpcError  # noqa: E402
from live_server import SCALE, LiveServer  # noqa: E402

# The examples import the installed package; here, the source tree stands in for it
# (tests/python_install.sh runs one from a real installation).
EXAMPLES_ENV = dict(os.environ, PYTHONPATH=os.path.join(HERE, ".."))


class Float32CodingTest(unittest.TestCase):
    """The base64 float32 coding of clouds and descriptor matrices (no server needed)."""

    def test_round_trip_and_strictness(self):
        values = [0.0, -1.5, 0.125, float("inf")]
        text = graspd.client.encode_float32(values)
        self.assertEqual(list(graspd.client.decode_float32(text, use_numpy=False)), values)
        self.assertEqual(graspd.client.decode_float32("", use_numpy=False), [])
        for bad in (text[:-1], text + "A", "$" + text[1:], text[:4] + "\n" + text[4:]):
            with self.assertRaises(ValueError, msg=bad):  # binascii.Error is a ValueError
                graspd.client.decode_float32(bad, use_numpy=False)


class LargeAnswerParsingTest(unittest.TestCase):
    """Large base64 members are cut out before json.loads and put back: the same message."""

    def same(self, message=None, raw=None):
        line = raw if raw is not None else \
            json.dumps(message, separators=(",", ":"), ensure_ascii=False).encode()
        for form in (line, bytearray(line), bytearray(line + b"\n")):
            self.assertEqual(graspd.client._loads(form), json.loads(form))

    def test_spliced_members_and_fallbacks(self):
        big = graspd.client.encode_float32([float(i) for i in range(20000)])
        self.same({"jsonrpc": "2.0", "id": 1, "result": {"shape": [1, 2], "values_base64": big,
                                                          "note": "ü", "n": [1, {"a": None}]}})
        # Two members, one nested in a list, a small one left alone.
        self.same({"result": {"points_base64": big, "normals_base64": big[:-4],
                              "runs": [{"values_base64": big}], "tiny_base64": "AAAA"}})
        # A key that only ends in _base64 inside a string; an escaped quote and a raw
        # non-ASCII character far into a value.
        self.same({"result": {"text": 'x_base64":"' + "A" * 70000, "values_base64": big}})
        self.same({"result": {"values_base64": big[:70000] + '"' + big[70000:]}})
        self.same({"result": {"values_base64": big[:70000] + "é" + big[70000:]}})
        # A value that looks like a placeholder, duplicate keys, a space after the colon, an
        # escaped underscore in the key.
        self.same({"result": {"values_base64": big, "other_base64": "@0"}})
        self.same(raw=b'{"r":{"v_base64":"' + big.encode() + b'","v_base64":"@0"}}')
        self.same(raw=b'{"r":{"v_base64": "' + big.encode() + b'"}}')
        self.same(raw=b'{"r":{"v\\u005fbase64":"' + big.encode() + b'"}}')

    def test_what_json_refuses_is_refused(self):
        big = graspd.client.encode_float32([float(i) for i in range(20000)]).encode()
        for raw in (b'{"r":{"v_base64":"' + big[:70000] + b"\t" + big[70000:] + b'"}}',
                    b'{"r":{"v_base64":"' + big + b'"}'):
            with self.assertRaises(ValueError):
                json.loads(raw)
            with self.assertRaises(ValueError):
                graspd.client._loads(raw)


class UnreadAnswerTest(unittest.TestCase):
    """A client that asks for a large answer and never reads it is closed after
    idle_timeout_s without progress; the server keeps serving the others."""

    def test_a_stalled_answer_closes_its_connection(self):
        import socket
        server = LiveServer("--idle-timeout-s", "1")
        try:
            source = os.path.join(HERE, "../../../data/clouds/milk_cartoon_all_small_clorox.pcd")
            shutil.copy(source, server.dir)
            with Client(data_dir=server.dir, timeout=120.0 * SCALE) as c:
                cloud = c.submit_object(type="cloud", path=os.path.basename(source))
                sleeper = socket.socket(socket.AF_UNIX)
                sleeper.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
                sleeper.connect(os.path.join(server.dir, "graspd.sock"))
                request = {"jsonrpc": "2.0", "id": 1, "method": "descriptor.compute",
                           "params": {"object": cloud["id"], "all_points": True,
                                      "radius_m": 0.01, "format": "base64"}}
                sleeper.sendall(json.dumps(request).encode() + b"\n")
                log_path = os.path.join(server.dir, "server.log")
                deadline = time.monotonic() + 60 * SCALE
                while time.monotonic() < deadline:
                    with open(log_path, encoding="utf-8") as f:
                        if "answer not read for 1 s" in f.read():
                            break
                    time.sleep(0.2)
                else:
                    self.fail("the stalled connection was not closed")
                sleeper.close()
            with Client(data_dir=server.dir) as fresh:  # (c itself idled past the 1 s)
                self.assertEqual(fresh.call("server.health")["status"], "ok")
        finally:
            server.stop()


def _glibc_has_hugetlb():
    import platform
    library, version = platform.libc_ver()
    return library == "glibc" and tuple(int(v) for v in version.split(".")[:2]) >= (2, 35)


@unittest.skipUnless(sys.platform.startswith("linux") and _glibc_has_hugetlb(),
                     "glibc.malloc.hugetlb needs glibc 2.35 on Linux")
class HugePagesTest(unittest.TestCase):
    """graspd serve restarts itself once with glibc's huge-page tunable, unless told not to,
    and logs what it did. (The process's /proc environ cannot tell: glibc writes into it while
    reading the tunables.)"""

    def check(self, tunables, expected):
        server = LiveServer(env={"GLIBC_TUNABLES": tunables})
        try:
            with Client(data_dir=server.dir) as c:
                self.assertIn("version", c.info())  # the restarted process serves
            with open(os.path.join(server.dir, "server.log"), encoding="utf-8") as f:
                log = f.read()
            self.assertIn("malloc huge pages: " + expected, log)
            self.assertNotIn("could not restart", log)
        finally:
            server.stop()

    def test_added_kept_and_refused(self):
        self.check("", "glibc.malloc.hugetlb=1 (restarted for it; kernel THP mode ")
        # Other tunables are kept beside it; an explicit setting (here: off) is left alone.
        self.check("glibc.malloc.check=0", "glibc.malloc.hugetlb=1 (restarted for it; ")
        self.check("glibc.malloc.hugetlb=0:glibc.malloc.check=0",
                   "glibc.malloc.hugetlb=0 (from GLIBC_TUNABLES)")


class TokenTest(unittest.TestCase):
    def test_token_is_sent(self):
        server = LiveServer("--token", "correct-horse-battery-staple")
        try:
            endpoint = Client.endpoint_from_data_dir(server.dir)
            with Client(endpoint, token="correct-horse-battery-staple") as c:
                self.assertTrue(c.info()["auth_required"])
            with Client(endpoint) as c:
                with self.assertRaises(RpcError) as e:
                    c.info()
                self.assertEqual(e.exception.code, -32001)
        finally:
            server.stop()


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = LiveServer()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def client(self, **kw):
        kw.setdefault("timeout", 120.0 * SCALE)
        return Client(data_dir=self.server.dir, **kw)

    def test_a_whole_frames_matrix_arrives_whole(self):
        # 241,407 DCH descriptors of 72 values: 93 MB of base64 in one answer line, more than
        # the server's 64 MiB bound on answers a client leaves unread (which closed the
        # connection until 2026-12-23). The line holds what the same request writes to a file.
        source = os.path.join(HERE, "../../../data/clouds/milk_cartoon_all_small_clorox.pcd")
        shutil.copy(source, self.server.dir)
        with self.client() as c:
            cloud = c.submit_object(type="cloud", path=os.path.basename(source))
            result = c.call("descriptor.compute", object=cloud["id"], all_points=True,
                            radius_m=0.01, format="base64")
            self.assertEqual(result["shape"], [cloud["points"], 72])
            self.assertGreater(len(result["values_base64"]), 64 << 20)
            c.call("descriptor.compute", object=cloud["id"], all_points=True, radius_m=0.01,
                   output="whole_frame.npy")
            c.call("object.delete", object=cloud["id"])
        with open(os.path.join(self.server.dir, "whole_frame.npy"), "rb") as f:
            npy = f.read()
        header = 10 + int.from_bytes(npy[8:10], "little")  # .npy version 1
        self.assertEqual(graspd.client._strict_b64decode(result["values_base64"]), npy[header:])

    def test_server_methods(self):
        with self.client() as c:
            self.assertEqual(c.info()["name"], "graspd")
            self.assertEqual(c.health()["status"], "ok")
            names = [m["name"] for m in c.discover()["methods"]]
            self.assertIn("sweep.start", names)

    def test_parameters_come_from_the_servers_request_tables(self):
        with self.client() as c:
            experiment = c.parameters("experiment.start")
            self.assertEqual(experiment["folds"]["default"], 10)
            self.assertEqual(experiment["bootstrap"]["default"], 2000)
            self.assertEqual(experiment["grid"]["schema"]["enum"], ["authors", "extended"])
            self.assertNotIn("default", experiment["report"])
            sweep = c.parameters("sweep.start")
            self.assertEqual(sweep["seed"]["default"], 1)
            self.assertIn("client_key", sweep)
            with self.assertRaises(KeyError):
                c.parameters("no.such.method")

    def test_unix_socket(self):
        with Client("unix:" + os.path.join(self.server.dir, "graspd.sock")) as c:
            self.assertEqual(c.health()["status"], "ok")

    def test_errors_are_raised_with_codes(self):
        with self.client() as c:
            with self.assertRaises(RpcError) as e:
                c.get_object("obj-999")
            self.assertEqual(e.exception.code, -32002)
            with self.assertRaises(RpcError) as e:
                c.call("object.get", object=5)
            self.assertEqual(e.exception.code, -32602)
            self.assertEqual(c.health()["status"], "ok")  # the connection still works

    def grid(self):
        return [[0.002 * i, 0.002 * j, 0.0] for i in range(21) for j in range(21)]

    def check_descriptors(self, use_numpy):
        with self.client(use_numpy=use_numpy) as c:
            cloud = c.submit_cloud(self.grid(), normals=[[0, 0, 1]] * 441, name="plane")
            self.assertEqual(cloud["points"], 441)
            matrix, result = c.descriptors(cloud["id"], points=[220], angles_deg=[0, 90],
                                           preset="schulz2017-label", radius_m=0.01)
            self.assertEqual(result["shape"], [2, 32])
            self.assertEqual(len(matrix), 2)
            self.assertEqual(len(matrix[0]), 32)
            inline, _ = c.descriptors(cloud["id"], points=[220], angles_deg=[0, 90],
                                      preset="schulz2017-label", radius_m=0.01, format="json")
            for r in range(2):
                for k in range(32):
                    self.assertEqual(float(matrix[r][k]), float(inline[r][k]))
            # A flat plane: every band's θ is 0.
            self.assertTrue(all(not math.isnan(float(v)) for v in matrix[0]))
            c.delete_object(cloud["id"])

    def test_every_descriptor_method(self):
        """Every method descriptor.compute offers, named as `method=` through descriptors()."""
        with self.client(use_numpy=False) as c:
            cloud = c.submit_cloud(self.grid(), normals=[[0, 0, 1]] * 441, name="plane")
            spec = next(m for m in c.discover()["methods"] if m["name"] == "descriptor.compute")
            offered = next(p for p in spec["params"] if p["name"] == "method")["schema"]["enum"]
            self.assertEqual(set(offered), {"dch", "shot", "spin", "fpfh"})
            dims = {"dch": 72, "shot": 352, "spin": 153, "fpfh": 33}
            for method in offered:
                matrix, result = c.descriptors(cloud["id"], points=[220], method=method,
                                               radius_m=0.01)
                self.assertEqual(result["method"], method)
                self.assertEqual(result["shape"], [1, dims[method]])
                self.assertEqual(len(matrix[0]), dims[method])
            # call() itself passes a parameter named "method" through.
            result = c.call("descriptor.compute", object=cloud["id"], points=[220], method="fpfh",
                            radius_m=0.01)
            self.assertEqual(result["dim"], 33)
            c.delete_object(cloud["id"])

    def test_descriptors_without_numpy(self):
        self.check_descriptors(use_numpy=False)

    @unittest.skipIf(graspd.client._np is None, "NumPy is not installed")
    def test_descriptors_with_numpy(self):
        self.check_descriptors(use_numpy=True)

    def test_capture_sweep_results(self):
        with self.client() as c:
            can = c.submit_object(type="model", source="can")
            cap = c.capture(can["id"], width=120, height=90, return_points="base64")
            self.assertEqual(len(cap["xyz"]), cap["points"])
            self.assertIn(cap["object"], [o["id"] for o in c.objects()])
            job = c.start_sweep(objects=[{"object": can["id"], "points_per_pose": 2}], client_key="py-1")
            self.assertEqual(c.start_sweep(objects=[{"object": can["id"], "points_per_pose": 2}],
                                           client_key="py-1"), job)
            seen = []
            status = c.wait(job, on_progress=seen.append, timeout=120 * SCALE)
            self.assertEqual(status["state"], "succeeded")
            self.assertEqual(c.job_status(job)["done"], 8)
            records = list(c.results(job, page_size=3))
            self.assertEqual([r["attempt"] for r in records], list(range(8)))
            self.assertEqual(sum(status["outcomes"].values()), 8)
            self.assertIn(job, [j["job"] for j in c.jobs("succeeded")])
            self.assertEqual(c.cancel(job)["state"], "succeeded")
            # An override that changes nothing is a Python warning, not a silent no-op.
            with self.assertWarnsRegex(UserWarning, "shake_time_s changes no outcome"):
                idle = c.start_sweep(objects=[{"object": can["id"], "points_per_pose": 1}],
                                     physics={"shake_time_s": 2.0})
            c.cancel(idle)
            # Cropped to the can: the table is gone from the stored cloud.
            on_can = c.capture(can["id"], width=120, height=90, crop="object")
            self.assertGreater(on_can["cropped_points"], 0)
            self.assertEqual(on_can["points"] + on_can["cropped_points"], cap["points"])

    def test_examples_run(self):
        out_dir = tempfile.mkdtemp(prefix="graspd-py-examples-")
        try:
            examples = os.path.join(HERE, "..", "examples")
            csv_path = os.path.join(out_dir, "attempts.csv")
            run = subprocess.run([sys.executable, os.path.join(examples, "batch_sweep.py"), "--data-dir",
                                  self.server.dir, "--seeds", "1", "2", "--points", "2", "--out", csv_path],
                                 capture_output=True, text=True, timeout=300 * SCALE, env=EXAMPLES_ENV)
            self.assertEqual(run.returncode, 0, run.stderr)
            with open(csv_path, encoding="utf-8") as f:
                self.assertEqual(len(f.readlines()), 1 + 2 * 16)  # header + 2 seeds × 2 poses × 2 points × 4 rolls
            run = subprocess.run([sys.executable, os.path.join(examples, "grasp_descriptors.py"), "--data-dir",
                                  self.server.dir, "--points", "2", "--out", os.path.join(out_dir, "can")],
                                 capture_output=True, text=True, timeout=300 * SCALE, env=EXAMPLES_ENV)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertIn("wrote", run.stdout)
        finally:
            shutil.rmtree(out_dir, ignore_errors=True)

    def test_benchmark_job(self):
        with self.client() as c:
            job = c.start_benchmark(rows=["roll"], top_k=1, candidate_points=4)
            self.assertEqual(c.wait(job, timeout=300 * SCALE)["state"], "succeeded")
            outcome = c.benchmark_results(job)
            results = outcome["results"]
            self.assertEqual(results["test_objects"], ["hammer"])
            self.assertTrue(outcome["report_dir"].startswith("reports/" + job + "-benchmark"))
            planners = results["planners"]
            for name in ("random", "antipodal", "model:roll", "antipodal+model:roll"):
                self.assertIn(name, planners)
                self.assertEqual(planners[name]["n_picks"], len(results["poses"]))
                self.assertIn("median", planners[name]["plan_time_s"])
            self.assertLessEqual(planners["model:roll"]["top_successes"],
                                 results["upper_bound"]["top_successes"])

    def test_execute_scores_a_planners_own_grasps(self):
        with self.client() as c:
            first = c.execute("hammer", pose="lying", points=[486], angles_deg=[0, 90],
                              with_cloud=True)
            self.assertEqual(first["poses"], ["upright", "lying"])
            self.assertEqual(len(first["records"]), 2)
            self.assertEqual(len(first["points"]), first["cloud_points"])
            # The sensed point's own coordinates give the same point and outcome back.
            again = c.execute("hammer", pose="lying", coordinates=[first["points"][486]],
                              angles_deg=[90])
            self.assertEqual(again["records"][0]["cloud_index"], 486)
            self.assertEqual(again["records"][0]["outcome"], first["records"][1]["outcome"])
            with self.assertRaises(RpcError) as refused:
                c.execute("hammer", pose="sideways", points=[1])
            self.assertIn("upright, lying", str(refused.exception))

    def test_experiment_batch(self):
        examples = os.path.join(HERE, "..", "examples")
        run = subprocess.run([sys.executable, os.path.join(examples, "seed_study.py"), "--data-dir",
                              self.server.dir, "--seeds", "1", "--rows", "dch", "roll",
                              "--bootstrap", "100"], capture_output=True, text=True,
                             timeout=600 * SCALE, env=EXAMPLES_ENV)
        self.assertEqual(run.returncode, 0, run.stderr)
        # The printed AUCs are those of the report the server wrote.
        with open(os.path.join(self.server.dir, "reports", "seed-study-paper-1", "results.json"),
                  encoding="utf-8") as f:
            results = json.load(f)
        for e in results["experiments"]:
            line = next(x for x in run.stdout.splitlines() if x.split()[1:2] == [e["name"]])
            self.assertAlmostEqual(float(line.split()[2]), e["descriptors"]["dch"]["auc"], places=3)
        # Submitting again with the same client key finds the same finished job.
        with self.client() as c:
            jobs = [j for j in c.jobs() if j["kind"] == "experiment"]
            self.assertEqual(len(jobs), 1)
            again = subprocess.run([sys.executable, os.path.join(examples, "seed_study.py"),
                                    "--data-dir", self.server.dir, "--seeds", "1", "--rows", "dch",
                                    "roll", "--bootstrap", "100"], capture_output=True, text=True,
                                   timeout=120 * SCALE, env=EXAMPLES_ENV)
            self.assertEqual(again.stdout, run.stdout)
            self.assertEqual(len([j for j in c.jobs() if j["kind"] == "experiment"]), 1)
            # Its models score new candidates on a sensed cloud.
            models = [m["model"] for m in c.models()]
            self.assertEqual(len(models), 4)
            can = c.submit_object(type="model", source="can")["id"]
            cloud = c.capture(can)["object"]
            scored = c.plan(models[0], cloud, all_points=True, angles_deg=[0, 90], top_k=2)
            self.assertEqual(len(scored["scores"]), 2 * len(scored["points"]))
            best = scored["best"]
            self.assertGreaterEqual(best[0]["score"], best[1]["score"])
            # A best point's index names the same point when given back, as in descriptors().
            again = c.plan(models[0], cloud, [best[0]["point"]], angles_deg=[best[0]["angle_deg"]])
            self.assertEqual(again["best"][0]["score"], best[0]["score"])
            self.assertEqual(again["best"][0]["position"], best[0]["position"])
            # NumPy arrays are taken wherever lists are, and a position names its nearest point.
            if graspd.client._np is not None:
                np = graspd.client._np
                by_array = c.plan(models[0], cloud, np.array([best[0]["point"]], dtype=np.int64),
                                  angles_deg=np.array([best[0]["angle_deg"]]))
                self.assertEqual(by_array["best"][0]["score"], best[0]["score"])
                by_position = c.plan(models[0], cloud,
                                     coordinates=np.array([best[0]["position"]], dtype=np.float64),
                                     angles_deg=[best[0]["angle_deg"]])
                self.assertEqual(by_position["best"][0]["position"], best[0]["position"])


if __name__ == "__main__":
    unittest.main()
