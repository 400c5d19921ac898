# src/python — the glint Python module: a package glint/ (__init__.py, the _glint extension,
# its .pyi stub) laid out in ${PROJECT_BINARY_DIR}/python so that
# PYTHONPATH=<build>/python finds it, and installed to GLINT_PYTHON_INSTALL_DIR.
pybind11_add_module(glint_python MODULE NO_EXTRAS module.cpp arrays.cpp bind_ndf.cpp bind_image.cpp bind_render.cpp)
set(GLINT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/glint)
set_target_properties(glint_python PROPERTIES OUTPUT_NAME _glint
                      LIBRARY_OUTPUT_DIRECTORY ${GLINT_PYTHON_PACKAGE_DIR})
target_include_directories(glint_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_python PRIVATE glint_render TBB::tbb glint_options)

set(GLINT_PYTHON_FILES __init__.py __init__.pyi _glint.pyi py.typed)
foreach(f IN LISTS GLINT_PYTHON_FILES)
  configure_file(glint/${f} ${GLINT_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS glint_python LIBRARY DESTINATION ${GLINT_PYTHON_INSTALL_DIR}/glint)
list(TRANSFORM GLINT_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/glint/)
install(FILES ${GLINT_PYTHON_FILES} DESTINATION ${GLINT_PYTHON_INSTALL_DIR}/glint)
