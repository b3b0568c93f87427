# core/python — graspd_engine, the descriptor engine as an in-process Python module (pybind11):
# `PYTHONPATH=build/core/python python3 -c "import graspd_engine"`. Built for Debian's
# interpreter (the one setup.sh installs NumPy for) when it is there.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_Development.Module_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "graspd_engine (the Python module) needs Python's headers and pybind11: "
    "install python3-dev and pybind11-dev (setup.sh does), or configure with "
    "-DGRASPD_PYTHON_MODULE=OFF")
endif()
# NO_EXTRAS: no link-time optimisation (the engine is graspd_core, already optimised; LTO only
# slowed the link and printed lto-wrapper notes).
pybind11_add_module(graspd_engine NO_EXTRAS engine_module.cpp)
target_link_libraries(graspd_engine PRIVATE graspd_core)
target_compile_definitions(graspd_engine PRIVATE GRASPD_VERSION="${PROJECT_VERSION}")
target_compile_options(graspd_engine PRIVATE ${GRASPD_WARNINGS})
# The baselines load the PCL plug-in on first use; the module finds it beside itself when
# installed (lib/graspd/python → lib/graspd) or by its build-tree path.
add_dependencies(graspd_engine graspd_pcl)
install(TARGETS graspd_engine LIBRARY DESTINATION lib/graspd/python)
