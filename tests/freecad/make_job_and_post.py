# Run by freecadcmd (FreeCAD 0.20): builds a CAM job on a box with filleted
# corners and a filleted pocket (a profile around it, a pocket op clearing the
# pocket), then writes in $TPSMOOTH_FREECAD_WORK:
#   reference.ngc   FreeCAD's own LinuxCNC post
#   smoothed.ngc    freecad/tpsmooth_post.py, found and loaded as the Path
#                   workbench loads a Job's post-processor
#   results.json    what each post call returned, failing calls included
# freecadcmd exits 0 even when a script raises: this one exits 1 on any
# error and 0 only after results.json is written.
#
# Environment: TPSMOOTH_FREECAD_WORK (output folder), TPSMOOTH_POST_DIR (the
# folder holding tpsmooth_post.py), TPSMOOTH (the tpsmooth command),
# TPSMOOTH_POST_ARGS (the post's arguments).

import json
import os
import sys
import traceback

import FreeCAD

WORK = os.environ["TPSMOOTH_FREECAD_WORK"]
POST_DIR = os.environ["TPSMOOTH_POST_DIR"]
POST_ARGS = os.environ.get("TPSMOOTH_POST_ARGS", "--tolerance 0.05")


def vertical_edges(shape):
    out = []
    for i, edge in enumerate(shape.Edges):
        a, b = (v.Point for v in edge.Vertexes) if len(edge.Vertexes) == 2 else (None, None)
        if a is not None and abs(a.x - b.x) < 1e-9 and abs(a.y - b.y) < 1e-9:
            out.append(i + 1)
    return out


def make_part(doc):
    # 40 x 30 x 10 mm, a 20 x 14 x 4 mm pocket from the top, every vertical
    # edge filleted with r = 4 mm (the default tool is 5 mm across).
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 40, 30, 10
    cavity = doc.addObject("Part::Box", "Cavity")
    cavity.Length, cavity.Width, cavity.Height = 20, 14, 5
    cavity.Placement.Base = FreeCAD.Vector(10, 8, 6)
    cut = doc.addObject("Part::Cut", "Cut")
    cut.Base, cut.Tool = box, cavity
    doc.recompute()
    fillet = doc.addObject("Part::Fillet", "Fillet")
    fillet.Base = cut
    fillet.Edges = [(i, 4.0, 4.0) for i in vertical_edges(cut.Shape)]
    doc.recompute()
    if not fillet.Shape.isValid() or len(fillet.Edges) != 8:
        raise RuntimeError("the filleted box is not valid (%d edges filleted)" % len(fillet.Edges))
    return fillet


def make_job(doc, part):
    import PathScripts.PathJob as PathJob
    import PathScripts.PathPocketShape as PathPocketShape
    import PathScripts.PathProfile as PathProfile

    job = PathJob.Create("Job", [part])
    tc = job.Tools.Group[0]  # the Job's default tool controller: a 5 mm end mill
    tc.HorizFeed = "3000 mm/min"
    tc.VertFeed = "600 mm/min"
    tc.SpindleSpeed = 12000
    model = job.Model.Group[0]
    floor = [
        "Face%d" % (i + 1)
        for i, f in enumerate(model.Shape.Faces)
        if f.Surface.__class__.__name__ == "Plane" and abs(f.BoundBox.ZMin - 6) < 1e-6 and abs(f.BoundBox.ZMax - 6) < 1e-6
    ]
    if len(floor) != 1:
        raise RuntimeError("expected one pocket floor at Z6, found %s" % floor)
    profile = PathProfile.Create("Profile", parentJob=job)  # no base: around the whole model
    profile.StepDown = 5
    pocket = PathPocketShape.Create("Pocket", parentJob=job)
    pocket.Base = [(model, floor)]
    pocket.StartDepth = 10
    pocket.StepDown = 2
    doc.recompute()
    for op in job.Operations.Group:
        if len(op.Path.Commands) < 5:
            raise RuntimeError("operation %s has no path" % op.Label)
    return job


def file_text(path):
    with open(path) as f:
        return f.read()


def without_output_time(gcode):
    # The LinuxCNC post stamps the time it was loaded in its header.
    return "".join(line for line in gcode.splitlines(True) if not line.startswith("(Output Time:"))


def main():
    import PathScripts.PathPost as PathPost
    import PathScripts.PathPreferences as PathPreferences
    from PathScripts.PathPostProcessor import PostProcessor
    from PathScripts.post import linuxcnc_post

    # Where the installation guide puts the post: the Path workbench's
    # search path (Preferences, Path, Job Preferences, Defaults, Path).
    PathPreferences.preferences().SetString(PathPreferences.DefaultFilePath, POST_DIR)
    results = {"available": PathPreferences.allAvailablePostProcessors()}

    doc = FreeCAD.newDocument("freecad_post_test")
    job = make_job(doc, make_part(doc))
    job.PostProcessor = "tpsmooth"
    job.PostProcessorArgs = POST_ARGS
    postlists = PathPost.CommandPathPost().buildPostList(job)
    if len(postlists) != 1:
        raise RuntimeError("expected one output file, the job has %d" % len(postlists))
    objects = postlists[0]

    reference = os.path.join(WORK, "reference.ngc")
    linuxcnc_post.export(objects, reference, "--no-show-editor")

    post = PostProcessor.load(job.PostProcessor)
    results["loaded_from"] = post.script.__file__
    smoothed = os.path.join(WORK, "smoothed.ngc")
    gcode = post.export(objects, smoothed, job.PostProcessorArgs)
    results["returned_what_it_wrote"] = gcode is not None and gcode == file_text(smoothed)
    again = post.export(objects, "-", job.PostProcessorArgs)
    results["to_stdout"] = again is not None and without_output_time(again) == without_output_time(gcode)
    results["wrote_no_dash_file"] = not os.path.exists("-") and not os.path.exists(os.path.join(WORK, "-"))

    # Failing calls return None and leave an existing file as it was.
    failing = {
        "missing_tool": POST_ARGS + " --tpsmooth " + os.path.join(WORK, "no-such-tpsmooth"),
        "tool_fails": POST_ARGS + " --machine " + os.path.join(WORK, "no-such-machine.ini"),
        "bad_argument": POST_ARGS + " --style g7",
    }
    results["failing"] = {}
    for name, args in failing.items():
        kept = os.path.join(WORK, name + ".ngc")
        with open(kept, "w") as f:
            f.write("(left as it was)\n")
        returned = post.export(objects, kept, args)
        results["failing"][name] = {"returned": returned, "file": file_text(kept)}

    with open(os.path.join(WORK, "results.json"), "w") as f:
        json.dump(results, f, indent=1)


try:
    main()
except BaseException:
    traceback.print_exc()
    sys.stdout.flush()
    sys.exit(1)
sys.exit(0)
