#!/usr/bin/env python3
"""GNU parallel front end over the real corpus of ../shared, killed midway and resumed.

scripts/batch/fba-parallel runs `render --size 64x64 -o FRAMES --sheet` and `export`
on every real stream and .fap of ../shared with two jobs. The whole run (parallel,
its job wrappers and the fbaplayer processes: every process of its session, as a
power cut would) is killed with SIGKILL once a quarter of the jobs have finished;
then no output may be visible under its final name unless it is whole. The run is resumed with --resume-failed; then the manifest must list
every job with its outputs and sizes, every output must be whole (PNG and GLB
checked by tests/batch/batch_check.py, not by fbaplayer), no temporary may be
left, and the outputs of the jobs that were killed must equal a run of the same
command that was never interrupted.

usage: test_batch_parallel.py FBAPLAYER SHARED_DIR WORK_DIR   (exit 0 pass, 1 fail, 77 no ../shared)
"""
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import batch_check  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FRONT_END = os.path.join(HERE, "..", "..", "scripts", "batch", "fba-parallel")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def session_members(sid):
    """Processes of session `sid` (GNU parallel gives each job its own process group, not its own session)."""
    pids = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % name) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(name))
    return pids


def kill_session(sid):
    """SIGKILL to every process of the session until none is left: front end, parallel, wrappers, fbaplayer."""
    for _ in range(100):
        members = session_members(sid)
        if not members:
            return
        for pid in members:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.05)
    fail("processes of the killed run survive: %s" % session_members(sid))


def same_output(a, b):
    """Files or folders with the same bytes."""
    if os.path.isdir(a) and os.path.isdir(b):
        names = sorted(os.listdir(a))
        return names == sorted(os.listdir(b)) and all(same_output(os.path.join(a, n), os.path.join(b, n)) for n in names)
    if os.path.isfile(a) and os.path.isfile(b):
        with open(a, "rb") as fa, open(b, "rb") as fb:
            return fa.read() == fb.read()
    return False


def main():
    fbaplayer, shared, work = batch_check.test_arguments(__doc__)
    if not shutil.which("parallel"):
        fail("GNU parallel is not installed (scripts/setup.sh installs the Debian package parallel)")
    inputs = batch_check.fresh_work(work, shared)
    if len(inputs) < 16:
        fail("expected the 8 real streams and 8 .fap files of %s, found %d inputs" % (shared, len(inputs)))
    listing = os.path.join(work, "inputs.txt")
    batch_check.write_listing(listing, inputs, "every real stream and .fap of ../shared")
    out = os.path.join(work, "out")
    argv = [FRONT_END, "-j", "2", "--fbaplayer", fbaplayer, "--root", shared, listing, out]
    argv += batch_check.command_arguments()
    jobs = len(inputs) * len(batch_check.COMMANDS)
    rows_dir = os.path.join(out, ".batch", "rows")
    print("run: " + shlex.join(argv))

    # 1. Start, then kill everything (a power cut) once a quarter of the jobs are done.
    t0 = time.monotonic()
    first = subprocess.Popen(argv, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    done_before = set()
    while True:
        if first.poll() is not None:
            fail("the run ended (exit %s) before it could be killed:\n%s" % (first.returncode, first.stdout.read().decode()))
        if os.path.isdir(rows_dir):
            done_before = set(os.listdir(rows_dir))
            if len(done_before) >= jobs // 4:
                break
        if time.monotonic() - t0 > 300:
            kill_session(first.pid)
            fail("fewer than %d jobs finished in 300 s" % (jobs // 4))
        time.sleep(0.05)
    kill_session(first.pid)
    first.wait()
    done_before = {int(n.split(".")[0]) for n in os.listdir(rows_dir) if n.endswith(".json")}
    print("killed after %.1f s with %d of %d jobs done" % (time.monotonic() - t0, len(done_before), jobs))
    if len(done_before) >= jobs:
        fail("every job had finished: nothing was killed midway")
    problems = []
    checked = 0
    for job in json.load(open(os.path.join(out, ".batch", "jobs.json")))["jobs"]:
        for o in job["outputs"]:
            if not os.path.exists(o):
                continue
            checked += 1
            try:
                if o.endswith(".frames"):
                    batch_check.check_frames(o, batch_check.output_frames(job["input"]))
                else:
                    batch_check.check_output(o)
            except Exception as e:  # noqa: BLE001 - any failure to read it is a corrupt output
                problems.append("after the kill: %s" % e)
    print("after the kill: %d outputs present, all checked; %d temporaries beside them" % (
        checked, len(batch_check.leftovers(out))))
    if os.path.exists(os.path.join(out, "manifest.jsonl")):
        problems.append("after the kill: a manifest exists although the run never finished")

    # 2. Resume.
    t1 = time.monotonic()
    resumed = subprocess.run(argv + ["--resume-failed"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
    text = resumed.stdout.decode(errors="replace")
    print(text.strip())
    print("resumed in %.1f s, exit %d" % (time.monotonic() - t1, resumed.returncode))
    rows = batch_check.check_manifest(os.path.join(out, "manifest.jsonl"), inputs, shared, out, problems)
    # The exit code: 0 when every job is done, 1 when one is rejected (the body-only stream, if render refuses it).
    want = 1 if any(r.get("status") == "rejected" for r in rows) else 0
    if resumed.returncode != want:
        problems.append("the resumed run exited %d, expected %d" % (resumed.returncode, want))
    # parallel's job log lists every job, each exactly once with its final exit code (resume rewrites failed ones).
    seen = {}
    with open(os.path.join(out, ".batch", "joblog")) as f:
        for line in f.readlines()[1:]:
            fields = line.rstrip("\n").split("\t")
            seen[int(fields[-1].split()[-1])] = int(fields[6])
    if sorted(seen) != list(range(jobs)):
        problems.append("the job log lists jobs %s" % sorted(seen))

    # 3. The jobs the kill interrupted: their outputs equal an uninterrupted run's, byte for byte.
    plan = json.load(open(os.path.join(out, ".batch", "jobs.json")))
    redo = [j for j in plan["jobs"] if j["index"] not in done_before][:3]
    for job in redo:
        ref_dir = os.path.join(work, "reference", str(job["index"]))
        os.makedirs(ref_dir)
        argv_ref = [a.replace(out, ref_dir) for a in job["argv"]]
        for o in job["outputs"]:
            os.makedirs(os.path.dirname(o.replace(out, ref_dir)), exist_ok=True)
        r = subprocess.run(argv_ref, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        for o in job["outputs"]:
            ref = o.replace(out, ref_dir)
            if r.returncode != 0:
                if os.path.exists(o):
                    problems.append("job %d: the reference run was rejected but the batch wrote %s" % (job["index"], o))
            elif not same_output(o, ref):
                problems.append("job %d: %s differs from an uninterrupted run" % (job["index"], o))
    print("compared %d interrupted jobs with uninterrupted runs" % len(redo))

    if problems:
        fail("\n  ".join([""] + problems))
    print("PASS: %d jobs, %d rows, %d outputs, killed at %d done, resumed" % (
        jobs, len(rows), sum(len(r.get("outputs", [])) for r in rows), len(done_before)))


if __name__ == "__main__":
    main()
