#!/usr/bin/env python3
"""readme_commands.py GRASPD GRASPCTL SOURCE_DIR — every graspd and graspctl command line the
READMEs show still parses: a renamed or removed flag fails here, not for a reader.

Each ```sh block of README.md and of every README.md under the tree is read; a command is a
line (continued with a trailing backslash) that starts with graspd or graspctl (by path, or
through an `alias graspctl=...` the block defines). Each runs with GRASPD_CHECK_ONLY=1, which
parses and checks the command line and runs nothing, and must exit 0; `--help` of every
subcommand named must succeed too. Lines that hand the command to the shell (pipes,
redirections, `&&`) are checked only up to the first such operator; a `for VAR in A …` loop's
variable stands for its first value.

The quick ones (graspd's describe, normals and capture: a second or two each) also run for
real, in a scratch folder where `data` is the checkout's data/ and `build` the build folder, so
that a command that parses but fails (a missing file, a refused combination) fails here too; so
do the lines `PYTHONPATH=build/... python3 …` (the in-process module), with this interpreter."""
import os
import re
import shlex
import subprocess
import sys
import tempfile

OPERATORS = {"|", "||", "&&", ";", ">", ">>", "<", "2>", "2>&1", "&"}
# graspd's subcommands whose README lines are run for real, not only parsed.
QUICK = {"describe", "normals", "capture"}


def fenced_lines(path):
    """(line number, command text) of every command line in the file's sh blocks."""
    out, block, pending, start = [], False, "", 0
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if line.startswith("```"):
                block = line.strip() in ("```sh", "```bash", "```shell") if not block else False
                continue
            if not block:
                continue
            text = line.strip()
            if not pending:
                start = number
            if text.endswith("\\"):
                pending += text[:-1] + " "
                continue
            text = (pending + text).strip()
            pending = ""
            if text and not text.startswith("#"):
                out.append((start, text))
    return out


def words_of(text):
    try:
        words = shlex.split(text, comments=True)
    except ValueError:
        return []
    for i, w in enumerate(words):
        if w in OPERATORS or w.startswith(">") or w.startswith("2>"):
            return words[:i]
    return words


# The global options that take a value (graspctl's connection flags).
VALUE_OPTIONS = {"--data-dir", "--connect", "--timeout-s", "--timeout", "--token"}


def subcommand_of(words):
    skip = False
    for w in words:
        if skip:
            skip = False
        elif w in VALUE_OPTIONS:
            skip = True
        elif not w.startswith("-"):
            return w
    return None


def run_for_real(command, cwd, env=None):
    """None when the command succeeds, else why not (its exit code and stderr, or a timeout)."""
    try:
        real = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return "ran, did not finish within 120 s"
    return None if real.returncode == 0 else f"ran, exit {real.returncode}: {real.stderr.strip()[:400]}"


def has_engine_module(build):
    folder = os.path.join(build, "core", "python")
    return os.path.isdir(folder) and any(n.startswith("graspd_engine") for n in os.listdir(folder))


def main():
    graspd, graspctl, source = sys.argv[1:4]
    programs = {"graspd": graspd, "graspctl": graspctl}
    readmes = []
    for root, dirs, files in os.walk(source):
        dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")
                   and d != "node_modules"]
        if "README.md" in files:
            readmes.append(os.path.join(root, "README.md"))
    failures, checked, ran, subcommands = [], 0, 0, set()
    scratch = tempfile.TemporaryDirectory(prefix="readme-commands-")
    os.symlink(os.path.join(os.path.abspath(source), "data"), os.path.join(scratch.name, "data"))
    build = os.path.dirname(os.path.dirname(os.path.abspath(graspd)))  # BUILD/server/graspd
    os.symlink(build, os.path.join(scratch.name, "build"))
    for readme in sorted(readmes):
        aliases, variables = {}, {}
        for number, text in fenced_lines(readme):
            alias = re.match(r'alias (\w+)="([^"]+)"', text)
            if alias:
                aliases[alias.group(1)] = shlex.split(alias.group(2))
                continue
            loop = re.match(r"for (\w+) in (\S+)", text)
            if loop:  # the loop's first value stands for its variable
                variables[loop.group(1)] = loop.group(2)
                continue
            for name, value in variables.items():
                text = re.sub(r"\$\{?" + name + r"\}?\b", value, text)
            python = re.match(r"PYTHONPATH=(build/\S+) python3 (.*)", text)
            # A build without the module (GRASPD_PYTHON_MODULE=OFF, the sanitized one) skips them.
            if python and not has_engine_module(build):
                continue
            where = f"{os.path.relpath(readme, source)}:{number}"
            if python:
                env = dict(os.environ, PYTHONPATH=os.path.join(scratch.name, python.group(1)))
                why = run_for_real([sys.executable] + shlex.split(python.group(2)), scratch.name,
                                   env)
                checked += 1
                ran += 1
                if why:
                    failures.append(f"{where}: {text}\n    {why}")
                continue
            words = words_of(text)
            if not words:
                continue
            if words[0] in aliases:
                words = aliases[words[0]] + words[1:]
            name = os.path.basename(words[0])
            if name not in programs:
                continue
            command = [programs[name]] + words[1:]
            env = dict(os.environ, GRASPD_CHECK_ONLY="1")
            result = subprocess.run(command, cwd=source, env=env, capture_output=True, text=True,
                                    timeout=60)
            checked += 1
            if result.returncode != 0:
                failures.append(f"{where}: {text}\n    exit {result.returncode}: "
                                f"{(result.stderr or result.stdout).strip()[:400]}")
            sub = subcommand_of(words[1:])
            if sub:
                subcommands.add((name, sub))
            if name == "graspd" and sub in QUICK and result.returncode == 0:
                ran += 1
                why = run_for_real(command, scratch.name)
                if why:
                    failures.append(f"{where}: {text}\n    {why}")
    for name, sub in sorted(subcommands):
        result = subprocess.run([programs[name], sub, "--help"], cwd=source, capture_output=True,
                                text=True, timeout=60)
        if result.returncode != 0:
            failures.append(f"{name} {sub} --help: exit {result.returncode}: "
                            f"{result.stderr.strip()[:400]}")
    for failure in failures:
        print("readme_commands:", failure, file=sys.stderr)
    scratch.cleanup()
    print(f"readme_commands: {checked} command lines in {len(readmes)} READMEs ({ran} of them "
          f"run), {len(subcommands)} subcommands' --help; {len(failures)} failed")
    return 1 if failures or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
