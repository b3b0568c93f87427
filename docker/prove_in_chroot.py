#!/usr/bin/env python3
"""prove_in_chroot.py — builds and runs docker/Dockerfile without a Docker engine, as proof.

Where no Docker engine runs (a CI container, a cluster node), this script reads the Dockerfile
and carries out its instructions itself, each stage in a fresh Debian root made by debootstrap
(the `debian:bookworm` and `debian:bookworm-slim` bases are both bookworm's minbase here), with
chroot for RUN and the Dockerfile's ENV, WORKDIR and USER. Then it runs the final stage as a
container would (ENTRYPOINT + CMD as the image's USER, with GRASPD_TOKEN set), waits until the
HEALTHCHECK command passes, runs the paper's experiment through the server with the image's own
graspctl (which loads the PCL baselines module, libsvm and every stock model), stops the server
with the STOPSIGNAL, restarts it on the same data directory to check that the volume keeps the
job, and checks that without a token the image refuses to serve. It prints each phase's time and
the size of the runtime root, and exits non-zero on the first thing that fails.

    sudo docker/prove_in_chroot.py [--work /var/tmp/graspd-proof] [--mirror URL] [--keep]

Needs root (debootstrap, chroot, mounts), debootstrap, and Debian's package mirror. About
25 minutes on 2 cores, most of it apt and the build. Only the instructions this project's
Dockerfile uses are understood; any other is an error, so the proof cannot silently skip one.
"""
import argparse
import fnmatch
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASES = {"debian:bookworm": "bookworm", "debian:bookworm-slim": "bookworm"}

# What the official images add to a minbase root: apt keeps no downloaded packages (both), and
# the -slim variant installs no documentation, manual pages or translations.
APT_CLEAN = ('DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb '
             '/var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };\n'
             'APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb '
             '/var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };\n'
             'Dir::Cache::pkgcache ""; Dir::Cache::srcpkgcache "";\n')
SLIM_EXCLUDES = ("/usr/share/doc/*", "/usr/share/man/*", "/usr/share/groff/*",
                 "/usr/share/info/*", "/usr/share/lintian/*", "/usr/share/linda/*",
                 "/usr/share/locale/*")


def dress_like(root, image):
    with open(os.path.join(root, "etc/apt/apt.conf.d/docker-clean"), "w") as f:
        f.write(APT_CLEAN)
    if not image.endswith("-slim"):
        return
    with open(os.path.join(root, "etc/dpkg/dpkg.cfg.d/docker"), "w") as f:
        f.writelines(f"path-exclude {p}\n" for p in SLIM_EXCLUDES)
        f.write("path-include /usr/share/doc/*/copyright\n")
    for pattern in SLIM_EXCLUDES:
        subprocess.run(["sh", "-c", f"rm -rf {root}{pattern}"], check=True)


def log(message):
    print(f"[prove {time.strftime('%H:%M:%S')}] {message}", flush=True)


def parse_dockerfile(path):
    """Instructions as (keyword, argument text), continuation lines joined, comments dropped."""
    instructions, pending = [], ""
    with open(path) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not pending and (not line.strip() or line.lstrip().startswith("#")):
                continue
            if line.endswith("\\"):
                pending += line[:-1] + " "
                continue
            line = pending + line
            pending = ""
            keyword, _, rest = line.strip().partition(" ")
            instructions.append((keyword.upper(), rest.strip()))
    return instructions


def exec_form(text):
    """["a", "b"] (exec form) or a shell string (shell form) as an argv."""
    if text.startswith("["):
        return json.loads(text)
    return ["/bin/sh", "-c", text]


def parse_env(text):
    words = shlex.split(text)
    if words and "=" not in words[0]:  # the legacy `ENV NAME value` form
        return {words[0]: " ".join(words[1:])}
    return dict(w.split("=", 1) for w in words)


class Stage:
    def __init__(self, root, name):
        self.root, self.name = root, name
        self.env = {"PATH": "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin",
                    "HOME": "/root", "LANG": "C.UTF-8"}
        self.workdir, self.user = "/", "root"
        self.entrypoint, self.cmd, self.healthcheck = [], [], None
        self.stopsignal = "SIGTERM"
        self.mounted = []

    def mount(self):
        for src, dst, opts in (("proc", "proc", ["-t", "proc"]), ("sysfs", "sys", ["-t", "sysfs"]),
                               ("/dev", "dev", ["--bind"]), ("/dev/pts", "dev/pts", ["--bind"])):
            target = os.path.join(self.root, dst)
            os.makedirs(target, exist_ok=True)
            subprocess.run(["mount", *opts, src, target], check=True)
            self.mounted.append(target)
        shutil.copy("/etc/resolv.conf", os.path.join(self.root, "etc/resolv.conf"))

    def unmount(self):
        for target in reversed(self.mounted):
            subprocess.run(["umount", target], check=True)
        self.mounted = []

    def chroot_argv(self, argv, user=None, extra_env=None):
        env = dict(self.env, **(extra_env or {}))
        user = user or self.user
        if user != "root":
            env["HOME"] = self.home_of(user)
        inner = "cd " + shlex.quote(self.workdir) + " && exec " + " ".join(map(shlex.quote, argv))
        return ["chroot", f"--userspec={user}:{user}", self.root, "/usr/bin/env", "-i",
                *[f"{k}={v}" for k, v in env.items()], "/bin/sh", "-c", inner]

    def home_of(self, user):
        with open(os.path.join(self.root, "etc/passwd")) as f:
            for line in f:
                fields = line.split(":")
                if fields[0] == user:
                    return fields[5]
        raise SystemExit(f"prove: USER {user} does not exist in stage {self.name}")

    def run(self, argv, **kwargs):
        return subprocess.run(self.chroot_argv(argv), **kwargs)


def mounts_under(path):
    path = os.path.realpath(path) + "/"
    with open("/proc/mounts") as f:
        return [m.split()[1] for m in f if (m.split()[1] + "/").startswith(path)]


def remove_root(path):
    """rmtree, but never through a mount (a bound /dev would take the host's with it)."""
    if os.path.exists(path):
        if mounts_under(path):
            raise SystemExit(f"prove: {path} still has mounts {mounts_under(path)}; unmount them")
        shutil.rmtree(path)


def context_files():
    """The build context: the repository's files, less what .dockerignore names."""
    patterns = []
    ignore = os.path.join(REPO, ".dockerignore")
    if os.path.exists(ignore):
        with open(ignore) as f:
            patterns = [p.strip().rstrip("/") for p in f if p.strip() and not p.startswith("#")]
    listed = subprocess.run(["git", "-C", REPO, "ls-files", "-co", "--exclude-standard", "-z"],
                            check=True, capture_output=True).stdout.decode().split("\0")

    def ignored(path):
        parts = path.split("/")
        prefixes = ["/".join(parts[:i]) for i in range(1, len(parts) + 1)]
        return any(fnmatch.fnmatch(p, pat) or fnmatch.fnmatch(p, pat.replace("**/", ""))
                   for pat in patterns for p in prefixes)

    return [p for p in listed if p and not ignored(p) and os.path.lexists(os.path.join(REPO, p))]


def copy_into(stage, sources, dest, from_root=None):
    dest_path = os.path.join(stage.root, os.path.join(stage.workdir, dest).lstrip("/"))
    if from_root is None:  # from the build context
        if sources != ["."]:
            raise SystemExit(f"prove: COPY from the context is understood only as `COPY . DIR`")
        for rel in context_files():
            target = os.path.join(dest_path, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(os.path.join(REPO, rel), target, follow_symlinks=False)
        return
    for src in sources:
        src_path = os.path.join(from_root, src.lstrip("/"))
        if os.path.isdir(src_path):
            shutil.copytree(src_path, dest_path, symlinks=True, dirs_exist_ok=True)
        else:
            os.makedirs(os.path.dirname(dest_path), exist_ok=True)
            shutil.copy2(src_path, dest_path, follow_symlinks=False)


def make_base(work, suite, mirror, timings):
    tarball = os.path.join(work, f"{suite}-minbase.tar")
    if not os.path.exists(tarball):
        started = time.monotonic()
        root = os.path.join(work, "debootstrap")
        remove_root(root)
        log(f"debootstrap --variant=minbase {suite} from {mirror}")
        subprocess.run(["debootstrap", "--variant=minbase", suite, root, mirror], check=True,
                       stdout=subprocess.DEVNULL)
        # The official images also take the point releases and security updates.
        os.remove(os.path.join(root, "etc/apt/sources.list"))
        security = mirror.replace("/debian", "/debian-security")
        with open(os.path.join(root, "etc/apt/sources.list.d/debian.sources"), "w") as f:
            f.write(f"Types: deb\nURIs: {mirror}\nSuites: {suite} {suite}-updates\n"
                    f"Components: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n"
                    f"\nTypes: deb\nURIs: {security}\nSuites: {suite}-security\n"
                    f"Components: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n")
        subprocess.run(["tar", "-C", root, "-cf", tarball, "."], check=True)
        remove_root(root)
        timings["debootstrap"] = time.monotonic() - started
    return tarball


def build(args, timings, stages):
    """Carries out the Dockerfile; `stages` (name → Stage) is filled as they start, so that the
    caller can unmount them whatever happens."""
    current = None
    instructions = parse_dockerfile(os.path.join(REPO, "docker/Dockerfile"))
    for keyword, text in instructions:
        if keyword == "FROM":
            if current:
                current.unmount()
            words = text.split()
            image = words[0]
            name = words[2] if len(words) == 3 and words[1].upper() == "AS" else str(len(stages))
            if image not in BASES:
                raise SystemExit(f"prove: no debootstrap recipe for base image {image}")
            root = os.path.join(args.work, f"stage-{name}")
            if args.rerun:
                if not os.path.isdir(root):
                    raise SystemExit(f"prove: --rerun needs {root} from an earlier --keep run")
            else:
                remove_root(root)
                os.makedirs(root)
                subprocess.run(["tar", "-C", root, "-xf",
                                make_base(args.work, BASES[image], args.mirror, timings)],
                               check=True)
                dress_like(root, image)
            current = Stage(root, name)
            stages[name] = current
            current.mount()
            log(f"stage {name}: FROM {image}")
            continue
        started = time.monotonic()
        if keyword in ("COPY", "RUN") and args.rerun:
            pass  # built by the earlier run
        elif keyword == "COPY":
            words = text.split()
            from_root = None
            if words[0].startswith("--from="):
                from_root = stages[words[0].split("=", 1)[1]].root
                words = words[1:]
            copy_into(current, words[:-1], words[-1], from_root)
        elif keyword == "RUN":
            log(f"stage {current.name}: RUN {text[:100]}{'…' if len(text) > 100 else ''}")
            if current.run(["/bin/sh", "-c", text]).returncode != 0:
                raise SystemExit(f"prove: RUN failed in stage {current.name}: {text}")
        elif keyword == "WORKDIR":
            current.workdir = os.path.join(current.workdir, text)
            os.makedirs(os.path.join(current.root, current.workdir.lstrip("/")), exist_ok=True)
        elif keyword == "ENV":
            current.env.update(parse_env(text))
        elif keyword == "USER":
            current.user = text
        elif keyword == "ENTRYPOINT":
            current.entrypoint = exec_form(text)
        elif keyword == "CMD":
            current.cmd = exec_form(text)
        elif keyword == "HEALTHCHECK":
            head, _, command = text.partition("CMD")
            options = dict(w.split("=", 1) for w in shlex.split(head))
            command = command.strip()
            current.healthcheck = (options, exec_form(command))
        elif keyword == "STOPSIGNAL":
            current.stopsignal = text
        elif keyword in ("VOLUME", "EXPOSE", "LABEL"):
            pass  # metadata for an engine; the run below uses the directory and port as they are
        else:
            raise SystemExit(f"prove: the Dockerfile instruction {keyword} is not understood")
        phase = f"{current.name}: {keyword}"
        timings[phase] = timings.get(phase, 0.0) + time.monotonic() - started
    return current


def seconds(text):
    return float(text.rstrip("s"))


def start_server(image, token, log_path):
    with open(log_path, "a") as server_log:
        return subprocess.Popen(
            image.chroot_argv(image.entrypoint + image.cmd, extra_env={"GRASPD_TOKEN": token}),
            stdout=server_log, stderr=subprocess.STDOUT)


def wait_healthy(image, server, token):
    options, command = image.healthcheck
    deadline = time.monotonic() + seconds(options.get("--start-period", "30s")) + 60
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise SystemExit(f"prove: the server exited with {server.returncode}; see its log")
        probe = subprocess.run(image.chroot_argv(command, extra_env={"GRASPD_TOKEN": token}),
                               capture_output=True, text=True,
                               timeout=seconds(options.get("--timeout", "30s")))
        if probe.returncode == 0:
            return probe.stdout.strip()
        time.sleep(1)
    raise SystemExit("prove: the HEALTHCHECK never passed")


def stop_server(image, server):
    server.send_signal(getattr(signal, image.stopsignal))
    try:
        server.wait(timeout=60)
    except subprocess.TimeoutExpired:
        server.kill()
        raise SystemExit(f"prove: the server ignored {image.stopsignal} for 60 s")
    if server.returncode != 0:
        raise SystemExit(f"prove: the server exited with {server.returncode}; see its log")


def run_container(image, timings, log_path):
    token = "proof-" + os.urandom(8).hex()
    ctl = ["graspctl", "--timeout", "600"]
    # As in a container: every process started in it (the HEALTHCHECK, `docker exec`) has the
    # container's environment, the token included.
    with_token = {"GRASPD_TOKEN": token}
    log(f"the server's log: {log_path}")

    started = time.monotonic()
    refused = subprocess.run(image.chroot_argv(image.entrypoint + image.cmd), capture_output=True,
                             text=True, timeout=60)
    if refused.returncode == 0 or "token" not in refused.stderr + refused.stdout:
        raise SystemExit("prove: without GRASPD_TOKEN the image should refuse to serve; it said: "
                         + refused.stderr + refused.stdout)
    log("without a token: refused, " + (refused.stderr + refused.stdout).strip().splitlines()[-1])

    server = start_server(image, token, log_path)
    log("healthy: " + wait_healthy(image, server, token))
    timings["run: start until healthy"] = time.monotonic() - started

    started = time.monotonic()
    experiment = subprocess.run(
        image.chroot_argv(ctl + ["--data-dir", image.env["GRASPD_DATA_DIR"], "experiment"],
                          extra_env=with_token), capture_output=True, text=True)
    if experiment.returncode != 0 or "AUC" not in experiment.stdout:
        stop_server(image, server)
        raise SystemExit("prove: the experiment failed:\n" + experiment.stdout + experiment.stderr)
    timings["run: the paper's experiment"] = time.monotonic() - started
    log("experiment through the image's server:\n" + experiment.stdout.strip())
    tcp = subprocess.run(image.chroot_argv(ctl + ["--connect", "127.0.0.1:7350", "--token", token,
                                                  "job", "list"]), capture_output=True, text=True)
    if tcp.returncode != 0:
        raise SystemExit("prove: graspctl over TCP with the token failed: " + tcp.stderr)
    jobs_before = tcp.stdout
    stop_server(image, server)
    log(f"{image.stopsignal}: the server exited 0")

    server = start_server(image, token, log_path)
    wait_healthy(image, server, token)
    again = subprocess.run(
        image.chroot_argv(ctl + ["--data-dir", image.env["GRASPD_DATA_DIR"], "job", "list"],
                          extra_env=with_token), capture_output=True, text=True)
    stop_server(image, server)
    if again.stdout != jobs_before:
        raise SystemExit("prove: after a restart the data directory lists other jobs:\n"
                         + jobs_before + "---\n" + again.stdout)
    log("restarted on the same data directory: the same jobs\n" + again.stdout.strip())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--work", default="/var/tmp/graspd-proof")
    parser.add_argument("--mirror", default="http://deb.debian.org/debian")
    parser.add_argument("--keep", action="store_true", help="keep the stage roots afterwards")
    parser.add_argument("--rerun", action="store_true",
                        help="run the image built by an earlier --keep run again (no COPY, RUN)")
    args = parser.parse_args()
    if os.geteuid() != 0:
        raise SystemExit("prove: needs root (debootstrap, chroot, mount)")
    os.makedirs(args.work, exist_ok=True)
    timings, started = {}, time.monotonic()
    image, stages = None, {}
    try:
        image = build(args, timings, stages)  # the final stage is left mounted
        run_container(image, timings, os.path.join(args.work, "server.log"))
    finally:
        for stage in stages.values():
            stage.unmount()
    size = subprocess.run(["du", "-sh", "--exclude=proc", "--exclude=sys", "--exclude=dev",
                           image.root], capture_output=True, text=True).stdout.split()[0]
    log(f"runtime root (the image's content): {size}")
    for phase, t in timings.items():
        if t >= 0.5:
            log(f"  {phase:<40} {t:7.0f} s")
    log(f"  {'total':<40} {time.monotonic() - started:7.0f} s")
    if not args.keep:
        for stage in stages.values():
            remove_root(stage.root)
    log("proof passed")


if __name__ == "__main__":
    sys.exit(main())
