#!/usr/bin/env python3
"""The per-clip side of fba's batch front ends (fba-parallel, fba-slurm).

A batch is a folder OUTROOT with OUTROOT/.batch/jobs.json: one job per (input,
command), each one fbaplayer process. The front ends only decide where and when
jobs run; every job is run by `fba_batch.py run` (GNU parallel) or
`fba_batch.py slice` (a Slurm array task), which writes that job's manifest row
to OUTROOT/.batch/rows/<index>.json; `collect` joins the rows into
OUTROOT/manifest.jsonl.

  plan    INPUTS --out OUTROOT -c CMD [-c CMD ...] [--root DIR] [--ext LIST] [--fbaplayer PATH]
  count   OUTROOT                       number of jobs
  run     OUTROOT INDEX [INDEX ...]     run jobs by index (0-based)
  slice   OUTROOT TASKS [TASK_ID]       run task TASK_ID's slice of TASKS (default $SLURM_ARRAY_TASK_ID)
  collect OUTROOT [--manifest FILE]     write the manifest; exit 0 when every job is done

INPUTS is a folder (searched recursively for --ext files, default .fap,.fba,.bap,
any letter case, hidden entries skipped) or a text file with one path a line
(blank lines and '#' comments ignored; relative paths are relative to the
file's folder). Each input's path relative to --root (default: the folder, or
the deepest folder holding every listed input) is mirrored under OUTROOT.

CMD is fbaplayer's arguments with placeholders: {in} the input path, {out}
OUTROOT/<relative path without its extension>, {rel} the relative path, {stem}
the file name without extension. Every argument that contains {out} names an
output of the job (a file or a folder); the manifest lists their sizes.

Manifest rows (JSON lines, in job order):
  {"index", "input", "command", "exit", "status", "seconds", "host", "outputs":
   [{"path", "bytes"[, "files"]}], "error"}
status: done (exit 0), skipped (exit 0, --skip-existing found the outputs: the
row of the run that made them is kept when there is one), rejected (exit 1),
usage (exit 2), crashed (a signal or another exit code), missing (never ran).
error: the first "error:" line fbaplayer printed (else its first line, or the
signal) for a job that did not exit 0.

Exit codes: 0 done, 1 some job not done (run/slice: the largest job exit code),
2 usage.
"""
import argparse
import json
import math
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import time

BATCH = ".batch"


def fail_usage(message):
    print("error: " + message, file=sys.stderr)
    sys.exit(2)


def batch_dir(root):
    return os.path.join(root, BATCH)


def write_atomic(path, text):
    tmp = "%s.tmp-%d" % (path, os.getpid())
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def load_jobs(root):
    path = os.path.join(batch_dir(root), "jobs.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        fail_usage("%s: cannot read the batch plan (%s); run the front end's plan first" % (path, e.strerror))


# ---------------------------------------------------------------- plan

def list_inputs(inputs, exts):
    """The input files (absolute, sorted) and the default root."""
    if os.path.isdir(inputs):
        root = os.path.abspath(inputs)
        found = []
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for name in filenames:
                if not name.startswith(".") and os.path.splitext(name)[1].lower() in exts:
                    found.append(os.path.join(dirpath, name))
        return sorted(found), root
    if not os.path.isfile(inputs):
        fail_usage("%s: no such folder or list file" % inputs)
    base = os.path.dirname(os.path.abspath(inputs))
    found = []
    with open(inputs, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            path = os.path.normpath(os.path.join(base, line))
            if not os.path.isfile(path):
                fail_usage("%s:%d: %s: no such file" % (inputs, number, line))
            found.append(path)
    root = os.path.commonpath([os.path.dirname(p) for p in found]) if found else base
    return found, root


def plan(args):
    exts = {("." + e.strip().lstrip(".")).lower() for e in args.ext.split(",") if e.strip()}
    inputs, default_root = list_inputs(args.inputs, exts)
    if not inputs:
        fail_usage("%s: no input files (%s)" % (args.inputs, ",".join(sorted(exts))))
    root = os.path.abspath(args.root) if args.root else default_root
    out = os.path.abspath(args.out)
    commands = [shlex.split(c) for c in args.command]
    for c in commands:
        if not c:
            fail_usage("-c needs fbaplayer arguments")
        if not any("{in}" in a for a in c):
            fail_usage("-c '%s' does not name the input ({in})" % shlex.join(c))
    fbaplayer = args.fbaplayer or os.environ.get("FBAPLAYER") or shutil.which("fbaplayer")
    if not fbaplayer:
        fail_usage("fbaplayer not found: pass --fbaplayer PATH (or set FBAPLAYER)")
    fbaplayer = os.path.abspath(fbaplayer) if os.sep in fbaplayer else fbaplayer
    jobs, outputs_seen = [], {}
    for path in inputs:
        rel = os.path.relpath(path, root)
        if rel.startswith(".."):
            fail_usage("%s is not inside --root %s" % (path, root))
        values = {"in": path, "out": os.path.join(out, os.path.splitext(rel)[0]), "rel": rel,
                  "stem": os.path.splitext(os.path.basename(path))[0]}
        for c in commands:
            argv = [fbaplayer]
            outputs = []
            for a in c:
                s = a
                for key, value in values.items():
                    s = s.replace("{" + key + "}", value)
                argv.append(s)
                if "{out}" in a:
                    outputs.append(s)
            for o in outputs:
                if o in outputs_seen:
                    fail_usage("%s and %s would both write %s" % (outputs_seen[o], path, o))
                outputs_seen[o] = path
            jobs.append({"index": len(jobs), "input": path, "rel": rel, "argv": argv, "outputs": outputs})
    os.makedirs(os.path.join(batch_dir(out), "rows"), exist_ok=True)
    os.makedirs(os.path.join(batch_dir(out), "logs"), exist_ok=True)
    text = json.dumps({"root": root, "out": out, "jobs": jobs}, indent=1) + "\n"
    path = os.path.join(batch_dir(out), "jobs.json")
    if args.keep and os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            if f.read() != text:
                fail_usage("%s: the inputs or commands differ from the run being resumed; "
                           "resume with the same ones, or start a new run in another folder" % path)
    else:
        write_atomic(path, text)
    print(len(jobs))


# ---------------------------------------------------------------- run

def output_entry(path, out_root):
    entry = {"path": os.path.relpath(path, out_root), "bytes": 0}
    if os.path.isdir(path):
        files = 0
        for dirpath, _, filenames in os.walk(path):
            for name in filenames:
                entry["bytes"] += os.path.getsize(os.path.join(dirpath, name))
                files += 1
        entry["files"] = files
    else:
        entry["bytes"] = os.path.getsize(path)
    return entry


def remove_leftovers(output):
    """Temporaries a killed earlier attempt left beside an output (AtomicFile's
    <path>.tmp-*, a frame folder's <dir>.tmp-<pid> and <dir>.old-<pid>). Only one
    attempt of a job runs at a time, so none of them is live."""
    parent = os.path.dirname(output) or "."
    name = os.path.basename(output)
    try:
        entries = os.listdir(parent)
    except OSError:
        return
    for e in entries:
        if e.startswith(name + ".tmp-") or e.startswith(name + ".old-"):
            p = os.path.join(parent, e)
            if os.path.isdir(p) and not os.path.islink(p):
                shutil.rmtree(p, ignore_errors=True)
            else:
                try:
                    os.remove(p)
                except OSError:
                    pass


def first_error(text, code):
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    for l in lines:
        if l.startswith("error:"):
            return l
    if code < 0:
        return "killed by signal %d" % -code
    return lines[0] if lines else "exit code %d, no message" % code


STATUS = {0: "done", 1: "rejected", 2: "usage"}


def run_job(plan_data, job):
    out_root = plan_data["out"]
    rows = os.path.join(batch_dir(out_root), "rows")
    row_path = os.path.join(rows, "%d.json" % job["index"])
    for o in job["outputs"]:
        remove_leftovers(o)
        os.makedirs(os.path.dirname(o), exist_ok=True)
    log_path = os.path.join(batch_dir(out_root), "logs", "%d.log" % job["index"])
    start = time.monotonic()
    with open(log_path, "w", encoding="utf-8", errors="replace") as log:
        try:
            child = subprocess.Popen(job["argv"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, text=True, errors="replace")
        except OSError as e:
            child = None
            text, code = "error: cannot start %s: %s" % (job["argv"][0], e.strerror), 127
        if child:
            # A front end stopping us (Ctrl-C, parallel --termseq, scancel) stops the clip too.
            def forward(signum, _frame):
                child.send_signal(signum)
            old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)}
            text, _ = child.communicate()
            code = child.returncode
            for s, h in old.items():
                signal.signal(s, h)
        log.write(text)
    seconds = time.monotonic() - start
    status = STATUS.get(code, "crashed")
    skipped = code == 0 and any(l.startswith("skipped ") for l in text.splitlines())
    if skipped:
        status = "skipped"
        try:
            with open(row_path, encoding="utf-8") as f:
                previous = json.load(f)
            if previous.get("status") == "done" and previous.get("command") == shlex.join(job["argv"]):
                return 0  # keep the row of the run that made the outputs
        except (OSError, ValueError):
            pass
    row = {"index": job["index"], "input": job["input"], "command": shlex.join(job["argv"]), "exit": code,
           "status": status, "seconds": round(seconds, 3), "host": socket.gethostname(),
           "outputs": [output_entry(o, out_root) for o in job["outputs"] if os.path.exists(o)],
           "error": None if code == 0 else first_error(text, code)}
    write_atomic(row_path, json.dumps(row) + "\n")
    return code if code >= 0 else 128 - code


def run(args):
    plan_data = load_jobs(args.out)
    jobs = plan_data["jobs"]
    worst = 0
    for index in args.index:
        if not 0 <= index < len(jobs):
            fail_usage("job %d: the plan has jobs 0..%d" % (index, len(jobs) - 1))
        worst = max(worst, run_job(plan_data, jobs[index]))
    sys.exit(worst)


def slice_range(count, tasks, task):
    per = math.ceil(count / tasks)
    return range(task * per, min(count, (task + 1) * per))


def run_slice(args):
    plan_data = load_jobs(args.out)
    task = args.task_id
    if task is None:
        if "SLURM_ARRAY_TASK_ID" not in os.environ:
            fail_usage("slice needs TASK_ID or $SLURM_ARRAY_TASK_ID")
        task = int(os.environ["SLURM_ARRAY_TASK_ID"])
    if args.tasks < 1 or not 0 <= task < args.tasks:
        fail_usage("task %d of %d" % (task, args.tasks))
    worst = 0
    for index in slice_range(len(plan_data["jobs"]), args.tasks, task):
        worst = max(worst, run_job(plan_data, plan_data["jobs"][index]))
    sys.exit(worst)


# ---------------------------------------------------------------- collect

def collect(args):
    plan_data = load_jobs(args.out)
    rows_dir = os.path.join(batch_dir(args.out), "rows")
    lines, counts = [], {}
    for job in plan_data["jobs"]:
        row = None
        try:
            with open(os.path.join(rows_dir, "%d.json" % job["index"]), encoding="utf-8") as f:
                row = json.load(f)
        except (OSError, ValueError):
            pass
        if row is None or row.get("command") != shlex.join(job["argv"]):
            row = {"index": job["index"], "input": job["input"], "command": shlex.join(job["argv"]), "exit": None,
                   "status": "missing", "seconds": None, "host": None, "outputs": [], "error": "the job never finished"}
        counts[row["status"]] = counts.get(row["status"], 0) + 1
        lines.append(json.dumps(row))
    manifest = args.manifest or os.path.join(args.out, "manifest.jsonl")
    write_atomic(manifest, "".join(l + "\n" for l in lines))
    summary = ", ".join("%d %s" % (counts[k], k) for k in sorted(counts))
    print("%s: %d jobs: %s" % (manifest, len(lines), summary))
    sys.exit(0 if counts.get("done", 0) + counts.get("skipped", 0) == len(lines) else 1)


def main():
    p = argparse.ArgumentParser(description="fba batch jobs (see the module docstring)")
    sub = p.add_subparsers(dest="what", required=True)
    a = sub.add_parser("plan")
    a.add_argument("inputs")
    a.add_argument("--out", required=True)
    a.add_argument("-c", "--command", action="append", required=True)
    a.add_argument("--root")
    a.add_argument("--ext", default=".fap,.fba,.bap")
    a.add_argument("--fbaplayer")
    a.add_argument("--keep", action="store_true", help="resume: the plan must equal the existing one")
    a = sub.add_parser("count")
    a.add_argument("out")
    a = sub.add_parser("run")
    a.add_argument("out")
    a.add_argument("index", type=int, nargs="+")
    a = sub.add_parser("slice")
    a.add_argument("out")
    a.add_argument("tasks", type=int)
    a.add_argument("task_id", type=int, nargs="?")
    a = sub.add_parser("collect")
    a.add_argument("out")
    a.add_argument("--manifest")
    args = p.parse_args()
    if args.what == "plan":
        plan(args)
    elif args.what == "count":
        print(len(load_jobs(args.out)["jobs"]))
    elif args.what == "run":
        run(args)
    elif args.what == "slice":
        run_slice(args)
    else:
        collect(args)


if __name__ == "__main__":
    main()
