# The Python package as a user installs it: a copy of the source tree (its
# build trees and git data left out), a venv of Debian's python3 with the
# system's site packages, pip install --no-build-isolation (CMake builds the
# module), and the module imported from the venv, its main functions at work.
# -DSOURCE=, -DWORK=, -DPYTHON= (Debian's python3).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/src)
file(GLOB entries RELATIVE ${SOURCE} ${SOURCE}/*)
foreach(e ${entries})
  if(NOT e MATCHES "^(build.*|\\.git|.*\\.egg-info)$")
    file(COPY ${SOURCE}/${e} DESTINATION ${WORK}/src PATTERN "__pycache__" EXCLUDE PATTERN "*.so" EXCLUDE)
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("python3 -m venv" ${PYTHON} -m venv --system-site-packages ${WORK}/v)
run("pip install" ${WORK}/v/bin/pip install --no-build-isolation --no-index ${WORK}/src)
set(check [=[
import os, sys, tpsmooth
assert os.path.realpath(tpsmooth.__file__).startswith(os.path.realpath(sys.prefix)), tpsmooth.__file__
for name in ("read", "smooth", "analyze", "plan", "write"):
    assert callable(getattr(tpsmooth, name)), name
passes = tpsmooth.read(sys.argv[1]).passes
result = tpsmooth.smooth(passes[0].path, tolerance=0.02)
assert 0 < result.deviation_certified <= 0.02, result.deviation_certified
print("installed module:", len(passes), "passes, deviation", result.deviation_certified)
]=])
run("the installed module" ${WORK}/v/bin/python -c "${check}" ${SOURCE}/examples/programs/04_noisy_contour_2d.ngc)
message(STATUS "${out}")
