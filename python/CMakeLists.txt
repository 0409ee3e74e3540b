# The `tactigrasp` Python package: build/python/tactigrasp/ holds the compiled _tactigrasp
# module next to links to __init__.py, its stub and py.typed, so
#   PYTHONPATH=build/python /usr/bin/python3 -c "import tactigrasp"
# works from the build tree. An install puts the package in
# <prefix>/lib/python3/dist-packages/tactigrasp (Debian's layout for /usr/bin/python3).
# The package finds the data directory next to itself (_location.py, configured per tree).
find_package(pybind11 CONFIG REQUIRED)
set(TG_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/tactigrasp)
set(TG_PYTHON_DESTINATION lib/python3/dist-packages/tactigrasp CACHE STRING
  "Where cmake --install puts the Python package, relative to the prefix")

file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO or stripping, so the link stays fast and the symbols stay for debugging.
pybind11_add_module(_tactigrasp MODULE NO_EXTRAS ${py_srcs})
target_link_libraries(_tactigrasp PRIVATE tactigrasp::tactigrasp)
target_compile_options(_tactigrasp PRIVATE ${TG_WARNINGS})
set_target_properties(_tactigrasp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TG_PYTHON_PACKAGE})

set(TG_PYTHON_FILES __init__.py __init__.pyi py.typed)
file(MAKE_DIRECTORY ${TG_PYTHON_PACKAGE})
foreach(f ${TG_PYTHON_FILES})
  file(REMOVE ${TG_PYTHON_PACKAGE}/${f})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/tactigrasp/${f} ${TG_PYTHON_PACKAGE}/${f} SYMBOLIC)
endforeach()
# The data directory relative to the package: build/share/tactigrasp in the build tree,
# <prefix>/share/tactigrasp in an install.
file(RELATIVE_PATH TG_PYTHON_DATA_RELATIVE ${TG_PYTHON_PACKAGE} ${PROJECT_BINARY_DIR}/${TG_DATA_DESTINATION})
configure_file(tactigrasp/_location.py.in ${TG_PYTHON_PACKAGE}/_location.py @ONLY)
file(RELATIVE_PATH TG_PYTHON_DATA_RELATIVE /prefix/${TG_PYTHON_DESTINATION} /prefix/${TG_DATA_DESTINATION})
configure_file(tactigrasp/_location.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_location.py @ONLY)

install(TARGETS _tactigrasp LIBRARY DESTINATION ${TG_PYTHON_DESTINATION})
list(TRANSFORM TG_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/tactigrasp/)
install(FILES ${TG_PYTHON_FILES} ${CMAKE_CURRENT_BINARY_DIR}/install/_location.py DESTINATION ${TG_PYTHON_DESTINATION})

if(TG_BUILD_TESTS)
  # The package's tests, the examples and the comparisons with the command line (TG_CLI).
  add_test(NAME python COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
    TG_CLI=$<TARGET_FILE:tactigrasp_cli> TG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    ${TG_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES TIMEOUT 600 LABELS python)
endif()
