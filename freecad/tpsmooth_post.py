# FreeCAD Path post-processor: FreeCAD's LinuxCNC post, then tpsmooth.
#
# Copy this file into FreeCAD's macro folder (or the folder set as the
# Path workbench's post-processor path) and choose "tpsmooth" as the Job's
# post-processor. See docs/freecad.md in the tpsmooth repository.

import argparse
import importlib
import json
import os
import shlex
import shutil
import subprocess
import tempfile

import FreeCAD
from PathScripts.post import linuxcnc_post

TOOLTIP = """
FreeCAD's LinuxCNC post, then tpsmooth: every feed pass is smoothed within
the tolerance (mm) where LinuxCNC runs it faster, and the program starts
with a comment block giving tpsmooth's summary.
"""

parser = argparse.ArgumentParser(prog="tpsmooth", add_help=False)
parser.add_argument("--tolerance", type=float, default=0.02,
                    help="band radius R in mm that the smoothed path stays within, default=0.02")
parser.add_argument("--style", default="auto", choices=["auto", "g1", "g5", "g5.2", "arcs"],
                    help="form of the rewritten passes (tpsmooth --gcode-style), default=auto")
parser.add_argument("--machine", help="LinuxCNC INI file whose limits the passes are judged by")
parser.add_argument("--tpsmooth",
                    help="the tpsmooth command, default: $TPSMOOTH, else tpsmooth on PATH")

TOOLTIP_ARGS = parser.format_help() + "\nand LinuxCNC's post arguments:\n" + linuxcnc_post.TOOLTIP_ARGS

# The LinuxCNC post's units, so that FreeCAD sets up the Job as for it.
UNITS = linuxcnc_post.UNITS
MACHINE_NAME = linuxcnc_post.MACHINE_NAME
CORNER_MIN = linuxcnc_post.CORNER_MIN
CORNER_MAX = linuxcnc_post.CORNER_MAX


class PostError(Exception):
    pass


def find_tpsmooth(given):
    candidate = given or os.environ.get("TPSMOOTH") or "tpsmooth"
    found = shutil.which(os.path.expanduser(candidate))
    if not found:
        raise PostError(
            "tpsmooth not found (%s): give --tpsmooth PATH, set TPSMOOTH, or put tpsmooth on PATH" % candidate)
    return found


def parse_arguments(argstring):
    try:
        ours, theirs = parser.parse_known_args(shlex.split(argstring or ""))
        linuxcnc_post.parser.parse_args(theirs)
    except SystemExit:  # argparse has printed what is wrong
        raise PostError("bad post arguments: %s" % argstring)
    if not ours.tolerance > 0:
        raise PostError("--tolerance %g: expected a band radius > 0 mm" % ours.tolerance)
    return ours, theirs


def comment(text):
    # One RS274NGC comment: no parentheses or line breaks inside it, and
    # shorter than LinuxCNC's longest line (255 characters).
    text = text.replace("(", "[").replace(")", "]").replace("\n", " ").replace("\r", " ")
    return "(" + text[:240] + ")"


def summary_block(args, report):
    passes = report.get("passes", [report])
    time = report["program_time"]
    kept = len(passes) if time["kept_whole"] else sum(1 for p in passes if p["unchanged"])
    after = time["after"]
    lines = ["R = %g mm, style %s: %d passes smoothed, %d kept as programmed, %d corners rounded"
             % (args.tolerance, args.style, len(passes) - kept, kept, time["corners_rounded"])]
    if "within_band" in time:  # the program's own blending is not bounded by R
        before = time["within_band"]
        lines.append("time on the LinuxCNC model %.3f s as programmed, its blends not bounded by R" % time["before"])
        lines.append("time within R %.3f s -> %.3f s, saved %.3f s = %.2f %%"
                     % (before, after, before - after, 100.0 * (before - after) / before if before > 0 else 0.0))
    else:
        before = time["before"]
        lines.append("time on the LinuxCNC model %.3f s -> %.3f s, saved %.3f s = %.2f %%"
                     % (before, after, before - after, 100.0 * (before - after) / before if before > 0 else 0.0))
    if time["kept_whole"]:
        lines.append("not faster as a whole: written as programmed")
    lines.append("motion lines %d -> %d" % (time["motion_lines_before"], time["motion_lines_after"]))
    lines.append("deviation from the programmed path %.4f mm, certified; within R as run"
                 % report.get("deviation_programmed", report["deviation_certified"]))
    for c in report.get("copied", []):
        lines.append("copied as programmed: %d %s, lines %d-%d of FreeCAD's program"
                     % (c["count"], c["reason"], c["first_line"], c["last_line"]))
    return "".join(comment("tpsmooth: " + line) + "\n" for line in lines)


def smooth(gcode, args):
    tool = find_tpsmooth(args.tpsmooth)
    with tempfile.TemporaryDirectory(prefix="tpsmooth-post-") as work:
        original = os.path.join(work, "freecad.ngc")
        smoothed = os.path.join(work, "smoothed.ngc")
        with open(original, "w") as f:
            f.write(gcode)
        command = [tool, "smooth", original, "-o", smoothed, "--tolerance", repr(args.tolerance),
                   "--gcode-style", args.style, "--json"]
        if args.machine:
            command += ["--machine", args.machine]
        run = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        if run.returncode != 0:
            raise PostError("%s exited with %d:\n%s" % (" ".join(command), run.returncode, run.stderr.strip()))
        try:
            report = json.loads(run.stdout)
        except ValueError as e:
            raise PostError("tpsmooth's summary is not JSON (%s): %s" % (e, run.stdout[:200]))
        with open(smoothed) as f:
            program = f.read()
    block = summary_block(args, report)
    if program.startswith("%"):  # the block goes after a leading % line
        first, _, rest = program.partition("\n")
        return first + "\n" + block + rest
    return block + program


def write_file(filename, text):
    # A temporary file beside the target, renamed when complete.
    folder = os.path.dirname(os.path.abspath(filename))
    fd, temporary = tempfile.mkstemp(prefix=".tpsmooth-", suffix=".ngc", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, filename)
    except BaseException:
        os.unlink(temporary)
        raise


def export(objectslist, filename, argstring):
    try:
        args, theirs = parse_arguments(argstring)
        show_editor = "--no-show-editor" not in theirs
        # A fresh LinuxCNC post: its options live in module globals.
        post = importlib.reload(linuxcnc_post)
        gcode = post.export(objectslist, "-", shlex.join(theirs + ["--no-show-editor"]))
        if gcode is None:
            raise PostError("FreeCAD's LinuxCNC post made no program")
        final = smooth(gcode, args)
        if FreeCAD.GuiUp and show_editor:
            from PathScripts import PostUtils

            dialog = PostUtils.GCodeEditorDialog()
            dialog.editor.setText(final)
            if dialog.exec_():
                final = dialog.editor.toPlainText()
        if filename != "-":
            write_file(filename, final)
    except (PostError, OSError) as e:
        FreeCAD.Console.PrintError("tpsmooth post: %s\n" % e)
        return None
    return final
