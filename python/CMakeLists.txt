# The Python module tpsmooth._tpsmooth, built beside python/tpsmooth/__init__.py
# (in place: PYTHONPATH=python imports it) or into TPSMOOTH_PYTHON_OUTPUT (pip).
pybind11_add_module(tpsmooth_python MODULE module.cpp)
set(TPSMOOTH_PYTHON_OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/tpsmooth CACHE PATH "Where the Python module is built")
set_target_properties(tpsmooth_python PROPERTIES OUTPUT_NAME _tpsmooth LIBRARY_OUTPUT_DIRECTORY ${TPSMOOTH_PYTHON_OUTPUT})
target_link_libraries(tpsmooth_python PRIVATE tpsmooth)
