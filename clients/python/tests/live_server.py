"""A graspd server for a test or a benchmark: started on an ephemeral port in a fresh data
directory, stopped (and the directory removed) by stop(). GRASPD_BINARY names the server;
GRASPD_TEST_TIME_SCALE stretches the waiting limits for a sanitized (slower) build."""

import json
import os
import shutil
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BINARY = os.environ.get("GRASPD_BINARY", os.path.join(HERE, "../../../build/server/graspd"))
# The factor on this file's waiting limits; tests/fuzz/sanitize_all.sh sets it for a sanitized
# (several times slower) server.
SCALE = max(1.0, float(os.environ.get("GRASPD_TEST_TIME_SCALE", "1")))


class LiveServer:
    def __init__(self, *args, env=None):
        """`args`: more flags for graspd serve; `env`: variables added to the environment."""
        self.dir = tempfile.mkdtemp(prefix="graspd-py-")
        self.log = open(os.path.join(self.dir, "server.log"), "w")
        self.proc = subprocess.Popen([BINARY, "serve", "--data-dir", self.dir, "--port", "0", *args],
                                     stdout=self.log, stderr=subprocess.STDOUT,
                                     env=dict(os.environ, **env) if env else None)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                with open(os.path.join(self.dir, "server.json"), encoding="utf-8") as f:
                    if json.load(f)["pid"] == self.proc.pid:
                        return
            except (OSError, ValueError):
                pass
            if self.proc.poll() is not None:
                raise RuntimeError("graspd serve exited")
            time.sleep(0.01)
        raise RuntimeError("graspd serve did not start")

    def stop(self):
        self.proc.terminate()
        self.proc.wait(30 * SCALE)
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)
