#!/usr/bin/env python3
"""manifests.py — the Kubernetes manifests of docker/k8s run as a cluster would run them, but
locally: the Indexed Job's command line (the image's ENTRYPOINT plus the container's args, with
$(VAR) expanded as Kubernetes expands it and the completion index set), once per index, then the
merge Job's; the shared volume is a temporary folder. The merged records must be byte for byte
those of the unsharded sweep with the same arguments.

    tests/k8s/manifests.py GRASPD_BINARY SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml


def entrypoint(dockerfile):
    """The image's ENTRYPOINT (exec form) from the Dockerfile."""
    for line in open(dockerfile):
        match = re.match(r"\s*ENTRYPOINT\s+(\[.*\])\s*$", line)
        if match:
            return yaml.safe_load(match.group(1))
    raise SystemExit(f"no ENTRYPOINT in {dockerfile}")


def only_job(path):
    docs = [d for d in yaml.safe_load_all(open(path)) if d]
    assert len(docs) == 1 and docs[0]["kind"] == "Job", f"{path}: one Job expected"
    return docs[0]


def command_line(job, index, binary, mounts, image_entrypoint):
    """argv of the Job's container for completion index `index`, paths under local folders."""
    pod = job["spec"]["template"]["spec"]
    (container,) = pod["containers"]
    env = {}
    for var in container.get("env", []):
        source = var.get("valueFrom", {}).get("fieldRef", {}).get("fieldPath", "")
        if "value" in var:
            env[var["name"]] = var["value"]
        elif source == "metadata.annotations['batch.kubernetes.io/job-completion-index']":
            env[var["name"]] = str(index)
        else:
            raise SystemExit(f"env {var['name']}: cannot set {source or var} locally")
    # Kubernetes expands $(NAME) in args from the container's env; an unknown name stays as is.
    expand = lambda arg: re.sub(r"\$\(([A-Za-z_][A-Za-z0-9_]*)\)",
                                lambda m: env.get(m.group(1), m.group(0)), arg)
    argv = container.get("command", image_entrypoint) + [expand(a) for a in container.get("args", [])]
    assert argv[0] == "graspd", f"the container runs {argv[0]}, not graspd"
    assert not any("$(" in a for a in argv), f"unexpanded variable in {argv}"
    volumes = {m["name"]: m["mountPath"] for m in container.get("volumeMounts", [])}
    def local(arg):
        for name, path in volumes.items():
            if arg == path or arg.startswith(path + "/"):
                return mounts[name] + arg[len(path):]
        return arg
    return [binary] + [local(a) for a in argv[1:]], pod, volumes


def run(argv):
    print("+", " ".join(argv), flush=True)
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise SystemExit(f"FAIL: exit {done.returncode}\n{done.stderr}")


def main():
    binary, source = sys.argv[1], sys.argv[2]
    k8s = os.path.join(source, "docker", "k8s")
    image_entrypoint = entrypoint(os.path.join(source, "docker", "Dockerfile"))
    shards = only_job(os.path.join(k8s, "sweep-shards.yaml"))
    merge = only_job(os.path.join(k8s, "sweep-merge.yaml"))
    spec = shards["spec"]
    assert spec["completionMode"] == "Indexed", "the shard Job must be an Indexed Job"
    completions = spec["completions"]
    work = tempfile.mkdtemp(prefix="graspd_k8s_")
    try:
        mounts = {"runs": os.path.join(work, "data")}
        os.makedirs(mounts["runs"])
        for index in range(completions):
            argv, pod, volumes = command_line(shards, index, binary, mounts, image_entrypoint)
            assert f"{index}/{completions}" in argv, f"pod {index} does not run shard {index}/{completions}"
            if index == 0:  # the init container prepares the volume, as in the cluster
                for init in pod.get("initContainers", []):
                    init_argv = [a.replace("/data", mounts["runs"]) for a in init["command"]]
                    run(init_argv)
            run(argv)
        merge_argv, _, _ = command_line(merge, 0, binary, mounts, image_entrypoint)
        run(merge_argv)
        merged = merge_argv[merge_argv.index("--out") + 1]

        # The unsharded sweep: the shard command line without --shard, --out and --threads.
        argv, _, _ = command_line(shards, 0, binary, mounts, image_entrypoint)
        whole = []
        skip = 0
        for arg in argv:
            if skip:
                skip -= 1
            elif arg in ("--shard", "--out"):
                skip = 1
            else:
                whole.append(arg)
        whole_out = os.path.join(work, "whole.jsonl")
        run(whole + ["--out", whole_out])
        same = open(merged, "rb").read() == open(whole_out, "rb").read()
        lines = sum(1 for _ in open(whole_out))
        if not same:
            raise SystemExit(f"FAIL: {merged} differs from the unsharded run's records")
        print(f"ok: {completions} indexed pods and the merge Job give the unsharded records "
              f"({lines} attempts)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
