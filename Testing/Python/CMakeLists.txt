# The `lamina` Python package from the Python VTK was built for (Debian's /usr/bin/python3 with
# python3-vtk9), with unittest; each module one ctest entry. PYTHONPATH holds only the build's
# site folder: vtkmodules comes from the interpreter's own dist-packages.
set(lamina_python_env
  "PYTHONPATH=${LAMINA_PYTHON_BUILD_SITE}"
  "LAMINA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "LAMINA_TEST_OUTPUT=${lamina_test_output}"
  "LAMINA_WINDOW=egl")

foreach (name IN ITEMS lamina_api lamina_render)
  add_test(NAME python.${name}
    COMMAND env -u DISPLAY "${LAMINA_PYTHON_EXECUTABLE}" -m unittest -v test_${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(python.${name} PROPERTIES
    ENVIRONMENT "${lamina_python_env}" LABELS "python;egl" TIMEOUT 300)
endforeach ()

# The README's Python example, as a user runs it.
add_test(NAME python.example.embedding
  COMMAND env -u DISPLAY "${LAMINA_PYTHON_EXECUTABLE}"
    "${PROJECT_SOURCE_DIR}/Examples/Python/lamina_embedding.py"
    "${lamina_test_output}/python-embedding.png")
set_tests_properties(python.example.embedding PROPERTIES
  ENVIRONMENT "${lamina_python_env}" LABELS "python;egl")

# The Python block of docs/python.md (the README's Python page), as it stands there.
add_test(NAME python.readme
  COMMAND env -u DISPLAY "${LAMINA_PYTHON_EXECUTABLE}"
    "${CMAKE_CURRENT_SOURCE_DIR}/run_readme_python.py" "${PROJECT_SOURCE_DIR}/docs/python.md"
    "${lamina_test_output}/python-readme")
set_tests_properties(python.readme PROPERTIES
  ENVIRONMENT "${lamina_python_env}" LABELS "python;egl")
