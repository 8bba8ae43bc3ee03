#!/usr/bin/env python3
"""LinuxCNC's own planner as the judge of tpsmooth's output.

Runs each program on LinuxCNC 2.9's simulator (shared/tools/linuxcnc), before
and after `tpsmooth smooth` at each tolerance and output style, beside the
peers a LinuxCNC user has without tpsmooth: the original with G64 P<R> Q<R>,
and the fair peer, the largest P (Q = P) whose as-run deviation stays within R.
Prints a Markdown table: LinuxCNC's measured motion time, tpsmooth's
prediction (its model of LinuxCNC's planner), lines, and the as-run deviation
from the original program's path (every servo-cycle sample).

The simulator runs in real time, one at a time: a 20 s program costs about
20 s per run, and each program takes a dozen runs.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
LCNC_PYTHON = "/usr/bin/python3"  # Debian's, with LinuxCNC's modules


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


class Bench:
    def __init__(self, args):
        self.a = args
        self.tools = os.path.join(args.shared, "tools", "linuxcnc")
        self.tool_table = os.path.join(args.shared, "corpus", "real", "tools.tbl")
        self.work = tempfile.mkdtemp(prefix="controller-bench-")

    def simulate(self, ngc, reference):
        """LinuxCNC's motion time of `ngc` and its as-run deviation from `reference`'s path."""
        trace = os.path.join(self.work, os.path.basename(ngc) + ".tsv")  # never beside the program
        r = run([LCNC_PYTHON, "lcnc_sim_time.py", ngc, "--vel", str(self.a.vel), "--acc", str(self.a.acc),
                 "--tool-table", self.tool_table, "--timeout", str(self.a.timeout), "--trace", trace],
                cwd=self.tools)
        try:
            sim = json.loads(r.stdout)
        except ValueError:
            return {"time": None, "error": (r.stderr or r.stdout).strip()[-200:]}
        if not sim.get("finished"):
            return {"time": None, "error": "did not finish: " + "; ".join(sim.get("errors", []))[:200]}
        # An error stops the program (the simulator's probe never touches: a
        # G38.2 ends it): the time is not the program's.
        if not sim.get("ok", True):
            return {"time": None, "error": "LinuxCNC stopped it: " + "; ".join(sim.get("errors", []))[:200]}
        d = run([LCNC_PYTHON, "lcnc_trace_deviation.py", reference, trace], cwd=self.tools)
        try:
            dev = json.loads(d.stdout)["max"]
        except (ValueError, KeyError):
            dev = None
        os.remove(trace)
        return {"time": sim["motion_time_s"], "deviation": dev}

    def predicted(self, ngc):
        r = run([self.a.tpsmooth, "analyze", ngc, "--json", "--feed", str(self.a.vel), "--accel", str(self.a.acc)])
        if r.returncode != 0:
            return None, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "exit %d" % r.returncode
        return json.loads(r.stdout)["program"]["time"], None

    def peer(self, src, p_mm, inch):
        """The program with every path-control mode replaced by G64 P Q (P = Q = p)."""
        p = p_mm / 25.4 if inch else p_mm
        words = "G64 P%.6g Q%.6g" % (p, p)
        with open(src, newline="") as f:
            lines = f.read().split("\n")
        mode = re.compile(r"G\s*6\s*[14](\s*\.\s*1)?(\s*[PQ]\s*[-+]?[\d.]+)*", re.I)
        out = [mode.sub(words, line) if not line.lstrip().startswith("(") else line for line in lines]
        start = 1 if out and out[0].strip() == "%" else 0
        out.insert(start, words)
        path = os.path.join(self.work, "peer-%g-%s" % (p_mm, os.path.basename(src)))
        with open(path, "w", newline="") as f:
            f.write("\n".join(out))
        return path

    @staticmethod
    def lines(path):
        with open(path, "rb") as f:
            return sum(1 for _ in f)

    def program(self, src, rows):
        name = os.path.basename(src)
        predicted, why = self.predicted(src)
        if predicted is None:
            rows.append("| %s | not read by tpsmooth: %s |||||||" % (name, why.replace("|", "/")))
            return
        if predicted > self.a.max_seconds:
            rows.append("| %s | machines %.0f s (model), over %g s: not run |||||||" %
                        (name, predicted, self.a.max_seconds))
            return
        with open(src, errors="replace") as f:
            inch = bool(re.search(r"G\s*20(?!\d)", f.read(), re.I))
        base = self.simulate(src, src)
        if base["time"] is None:
            rows.append("| %s | original: %s |||||||" % (name, base["error"]))
            return
        rows.append("| %s | original | %d | %.3f | %.3f | %s | |" %
                    (name, self.lines(src), base["time"], predicted, fmt_dev(base["deviation"])))
        for R in self.a.tolerances:
            for style in self.a.styles:
                out = os.path.join(self.work, "R%g-%s-%s" % (R, style, name))
                r = run([self.a.tpsmooth, "smooth", src, "-o", out, "-R", str(R), "--gcode-style", style, "--json",
                         "--feed", str(self.a.vel), "--accel", str(self.a.acc)])
                if r.returncode != 0:
                    rows.append("| %s | R %g %s: smooth failed: %s |||||||" %
                                (name, R, style, r.stderr.strip()[-120:].replace("|", "/")))
                    continue
                after = json.loads(r.stdout)["program_time"]["after"]
                sim = self.simulate(out, src)
                rows.append("| %s | R %g, %s | %d | %s | %.3f | %s | %s |" %
                            (name, R, style, self.lines(out), fmt_time(sim), after, fmt_dev(sim.get("deviation")),
                             verdict(sim, base, R)))
            if self.a.no_peers:
                continue
            # The peers: G64 P R Q R, then the largest P that stays within R as run.
            fair = None
            for k, p in enumerate(self.a.peer_fractions):
                peer = self.peer(src, p * R, inch)
                sim = self.simulate(peer, src)
                pred, _ = self.predicted(peer)
                if k == 0:
                    rows.append("| %s | R %g, peer G64 P%g Q%g | %d | %s | %s | %s | |" %
                                (name, R, R, R, self.lines(peer), fmt_time(sim),
                                 "%.3f" % pred if pred is not None else "-", fmt_dev(sim.get("deviation"))))
                if sim["time"] is not None and sim.get("deviation") is not None and sim["deviation"] <= R:
                    fair = (p * R, sim, pred, peer)
                    break
            if fair:
                p, sim, pred, peer = fair
                rows.append("| %s | R %g, fair peer G64 P%.4g Q%.4g | %d | %s | %s | %s | |" %
                            (name, R, p, p, self.lines(peer), fmt_time(sim),
                             "%.3f" % pred if pred is not None else "-", fmt_dev(sim.get("deviation"))))
            else:
                rows.append("| %s | R %g, fair peer: none within R down to P = %g |||||||" %
                            (name, R, self.a.peer_fractions[-1] * R))


def fmt_time(sim):
    return "%.3f" % sim["time"] if sim.get("time") is not None else "failed: " + sim.get("error", "")


def fmt_dev(d):
    return "%.4f" % d if d is not None else "-"


def verdict(sim, base, R):
    if sim.get("time") is None:
        return "FAILED"
    notes = []
    if sim.get("deviation") is not None and sim["deviation"] > R:
        notes.append("out of band")
    notes.append("%+.1f %%" % (100.0 * (sim["time"] - base["time"]) / base["time"]))
    return ", ".join(notes)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("programs", nargs="*", help="G-code files (default: the bundled examples and shared/corpus/real)")
    ap.add_argument("--tpsmooth", default=os.path.join(ROOT, "build", "bin", "tpsmooth"))
    ap.add_argument("--shared", default=os.path.normpath(os.path.join(ROOT, "..", "shared")))
    ap.add_argument("--vel", type=float, default=400.0)
    ap.add_argument("--acc", type=float, default=4000.0)
    ap.add_argument("--tolerances", type=float, nargs="+", default=[0.01, 0.05])
    ap.add_argument("--styles", nargs="+", default=["auto", "g5", "arcs"])
    ap.add_argument("--peer-fractions", type=float, nargs="+", default=[1.0, 0.8, 0.6, 0.4, 0.2])
    ap.add_argument("--no-peers", action="store_true", help="leave out the G64 P Q peers (tpsmooth's rows only)")
    ap.add_argument("--max-seconds", type=float, default=60.0, help="skip programs the model says take longer")
    ap.add_argument("--timeout", type=float, default=200.0)
    ap.add_argument("--output", help="also write the table to this file")
    a = ap.parse_args()
    # The simulator runs in its own folder: every path absolute.
    programs = [os.path.abspath(p) for p in a.programs]
    a.tpsmooth = os.path.abspath(a.tpsmooth)
    if not programs:
        ex = os.path.join(ROOT, "examples", "programs")
        corpus = os.path.join(a.shared, "corpus", "real")
        programs = sorted(os.path.join(ex, f) for f in os.listdir(ex) if f.endswith(".ngc"))
        programs += sorted(os.path.join(corpus, f) for f in os.listdir(corpus) if f.endswith((".ngc", ".nc")))
    bench = Bench(a)
    rows = ["| program | run | lines | LinuxCNC s | tpsmooth predicts s | as-run deviation mm | vs original |",
            "|---|---|---|---|---|---|---|"]
    for src in programs:
        bench.program(src, rows)
        print(rows[-1], file=sys.stderr, flush=True)
    table = "\n".join(rows) + "\n"
    sys.stdout.write(table)
    if a.output:
        with open(a.output, "w") as f:
            f.write(table)


if __name__ == "__main__":
    main()
