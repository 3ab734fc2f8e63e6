#!/usr/bin/env python3
"""Runs the bad-input corpus (tests/bad_inputs/README.md): every case must be refused cleanly.

For each case dir cases/<program>/<case>/: run `<bin>/<program> <cmd>` and check exit code 2,
exactly one non-empty line on stderr containing `expect`, nothing on stdout, nothing written
under {out} or the working folder, the case dir unchanged, and the time and peak memory limits.
"""
import argparse
import hashlib
import os
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))


def snapshot(root):
    """Path -> (kind, size, sha1) of everything under root (a missing root: empty)."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            out[os.path.relpath(os.path.join(dirpath, d), root)] = ("dir",)
        for f in filenames:
            p = os.path.join(dirpath, f)
            if os.path.islink(p) or not os.path.isfile(p):
                out[os.path.relpath(p, root)] = ("other",)
                continue
            with open(p, "rb") as fh:
                out[os.path.relpath(p, root)] = ("file", hashlib.sha1(fh.read()).hexdigest())
    return out


def read_line(path):
    with open(path, encoding="utf-8") as fh:
        lines = [l.rstrip("\n") for l in fh.read().splitlines()]
    lines = [l for l in lines if l.strip() and not l.startswith("#")]
    if len(lines) != 1:
        raise ValueError(f"{path}: expected exactly one line")
    return lines[0]


def run_case(program_path, case_dir, args):
    """Returns a list of failure strings (empty: the case passed) and (seconds, peak MB)."""
    failures = []
    before = snapshot(case_dir)
    work = tempfile.mkdtemp(prefix="bad_inputs_")
    try:
        out = os.path.join(work, "out")  # fresh, nonexistent
        gen = os.path.join(work, "gen")
        cwd = os.path.join(work, "cwd")
        os.mkdir(gen)
        os.mkdir(cwd)
        setup = os.path.join(case_dir, "generate.py")
        if os.path.exists(setup):
            subprocess.run([sys.executable, setup, gen], check=True, cwd=gen)
        cmd = read_line(os.path.join(case_dir, "cmd"))
        expect = read_line(os.path.join(case_dir, "expect"))
        subst = {"{case}": case_dir, "{out}": out, "{src}": SRC, "{gen}": gen}
        argv = []
        for a in shlex.split(cmd):
            for k, v in subst.items():
                a = a.replace(k, v)
            argv.append(a)
        for k, v in subst.items():
            expect = expect.replace(k, v)
        t0 = time.monotonic()
        with open(os.path.join(work, "stdout"), "w+b") as so, \
                open(os.path.join(work, "stderr"), "w+b") as se:
            proc = subprocess.Popen([program_path] + argv, cwd=cwd, stdin=subprocess.DEVNULL,
                                    stdout=so, stderr=se, start_new_session=True)
            # wait4: this child's own peak memory.
            while True:
                pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
                if pid:
                    break
                if time.monotonic() - t0 > args.timeout:
                    os.killpg(proc.pid, signal.SIGKILL)
                    pid, status, usage = os.wait4(proc.pid, 0)
                    failures.append(f"still running after {args.timeout} s (killed)")
                    break
                time.sleep(0.005)
            proc.returncode = os.waitstatus_to_exitcode(status)
            seconds = time.monotonic() - t0
            peak_mb = usage.ru_maxrss / 1024.0
            so.seek(0)
            se.seek(0)
            stdout, stderr = so.read(), se.read()
        err = stderr.decode("utf-8", "replace")
        if proc.returncode != 2:
            failures.append(f"exit code {proc.returncode}, expected 2")
        if stdout:
            failures.append("wrote to stdout: " + stdout.decode("utf-8", "replace")[:200])
        lines = err.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        if len(lines) != 1 or not lines[0].strip():
            failures.append(f"stderr is {len(lines)} lines, expected one")
        if expect not in err:
            failures.append(f"stderr lacks '{expect}'")
        if os.path.exists(out) and (not os.path.isdir(out) or os.listdir(out)):
            failures.append("wrote under {out}: " + ", ".join(sorted(snapshot(out))[:5]))
        if os.listdir(cwd):
            failures.append("wrote into the working folder: " + ", ".join(os.listdir(cwd)[:5]))
        if snapshot(case_dir) != before:
            failures.append("changed the case folder")
        if seconds > args.max_seconds:
            failures.append(f"took {seconds:.1f} s (limit {args.max_seconds} s)")
        if failures:
            failures.append("stderr: " + err.strip()[:400])
        return failures, seconds, peak_mb
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--bin", required=True, help="folder of the programs (build/bin)")
    ap.add_argument("--only", help="run the cases of this program only")
    ap.add_argument("--case", help="run the cases whose name contains this only")
    ap.add_argument("--timeout", type=float, default=60.0, help="kill a case after (s)")
    ap.add_argument("--max-seconds", type=float, default=20.0,
                    help="a refusal taking longer fails (s; generous for loaded machines)")
    ap.add_argument("--max-rss-mb", type=float, default=1024.0,
                    help="a refusal whose peak memory exceeds this fails (MB)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every case")
    args = ap.parse_args()

    root = os.path.join(HERE, "cases")
    programs = sorted(os.listdir(root))
    if args.only:
        programs = [p for p in programs if p == args.only]
        if not programs:
            print(f"no cases for {args.only}", file=sys.stderr)
            return 1
    total, failed, peak_seen = 0, [], 0.0
    slowest = (0.0, "")
    for program in programs:
        exe = os.path.abspath(os.path.join(args.bin, program))
        if not os.access(exe, os.X_OK):
            print(f"{exe}: not built", file=sys.stderr)
            return 1
        for case in sorted(os.listdir(os.path.join(root, program))):
            if args.case and args.case not in case:
                continue
            case_dir = os.path.join(root, program, case)
            total += 1
            try:
                problems, seconds, peak_mb = run_case(exe, case_dir, args)
            except (ValueError, OSError, subprocess.CalledProcessError) as e:
                problems, seconds, peak_mb = [f"bad case: {e}"], 0.0, 0.0
            if peak_mb > args.max_rss_mb:
                problems.append(f"peak memory {peak_mb:.0f} MB (limit {args.max_rss_mb:.0f} MB)")
            peak_seen = max(peak_seen, peak_mb)
            slowest = max(slowest, (seconds, f"{program}/{case}"))
            name = f"{program}/{case}"
            if problems:
                failed.append(name)
                print(f"FAIL {name}\n  " + "\n  ".join(problems))
            elif args.verbose:
                print(f"ok   {name} ({seconds:.2f} s)")
    print(f"{total - len(failed)} of {total} cases refused cleanly; slowest {slowest[1]} "
          f"{slowest[0]:.2f} s; peak memory of any case {peak_seen:.0f} MB")
    return 1 if failed or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
