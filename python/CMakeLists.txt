# The Python package furrow: the pybind11 module furrow._core over the
# public C++ API (furrow::io, furrow::sim), the pure-Python package around
# it (python/furrow), and Furrow's LCM types for Python (lcm-gen -p:
# the package furrow_lcm). Built and installed by `pip install .`
# (scikit-build-core, pyproject.toml), which installs the component
# "python" only; see python/README.md.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# 2.12 or later: the first that reads NumPy 2 arrays (Debian 12's 2.10 does
# not); pip installs it from PyPI (pyproject.toml, requirements-python.txt).
find_package(pybind11 2.12 CONFIG REQUIRED)

pybind11_add_module(furrow_python MODULE src/furrow_python.cc)
set_target_properties(furrow_python PROPERTIES OUTPUT_NAME _core)
target_link_libraries(furrow_python PRIVATE furrow::io furrow::sim)
furrow_set_warnings(furrow_python)

set(lcm_py_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes_python)
file(GLOB lcm_files ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
add_custom_command(OUTPUT ${lcm_py_dir}/furrow_lcm/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${lcm_py_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${lcm_py_dir}
  COMMAND ${LCM_GEN_EXECUTABLE} -p --ppath ${lcm_py_dir} ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen -p: furrow_lcm for Python")
add_custom_target(furrow_python_lcmtypes ALL DEPENDS ${lcm_py_dir}/furrow_lcm/__init__.py)
add_dependencies(furrow_python furrow_python_lcmtypes)

install(TARGETS furrow_python LIBRARY DESTINATION furrow COMPONENT python)
install(DIRECTORY furrow/ DESTINATION furrow COMPONENT python
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${lcm_py_dir}/furrow_lcm DESTINATION . COMPONENT python)
