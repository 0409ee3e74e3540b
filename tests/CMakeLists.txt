# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>.
# Tests find models/ and fixtures through TG_SOURCE_DIR.
function(tg_module_tests module)
  cmake_parse_arguments(T "" "" "DEPS;ENVIRONMENT" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${module} ${srcs})
  target_link_libraries(test_${module} PRIVATE tactigrasp::tactigrasp GTest::gtest_main ${T_DEPS})
  target_compile_options(test_${module} PRIVATE ${TG_WARNINGS})
  target_compile_definitions(test_${module} PRIVATE TG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${T_ENVIRONMENT}")
endfunction()

tg_module_tests(core)
tg_module_tests(geometry DEPS CGAL::CGAL)
tg_module_tests(hand)
tg_module_tests(collision)
tg_module_tests(sim)
tg_module_tests(quality DEPS CGAL::CGAL)
tg_module_tests(physics)
# XGBoost's OpenMP threads spin at each barrier: on a machine busy with other tests a
# 2-thread fit then takes 100x longer. Passive waiting keeps the trees identical.
tg_module_tests(learning ENVIRONMENT OMP_WAIT_POLICY=passive)
tg_module_tests(planning)
tg_module_tests(experience)
tg_module_tests(pipeline)
tg_module_tests(experiments)
tg_module_tests(cli)
tg_module_tests(viz)
tg_module_tests(limits)
if(TG_WITH_MUJOCO)
  tg_module_tests(mujoco DEPS tg_mujoco_scene)  # the lift scene in MuJoCo (bench/mujoco_scene.hpp)
endif()

# The viewer's pages in headless Chromium (tests/viz/browser_test.py; skipped, exit 77, when
# chromium is missing: cmake/install-deps.sh installs it).
foreach(case grasp patches trial)
  add_test(NAME viz_browser_${case}
    COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viz/browser_test.py ${case} --cli $<TARGET_FILE:tactigrasp_cli>
            --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/viz_browser)
  set_tests_properties(viz_browser_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
endforeach()
# `view --serve`: the page on 127.0.0.1, rebuilt when the watched folder changes.
add_test(NAME viz_serve COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viz/serve_test.py
  --cli $<TARGET_FILE:tactigrasp_cli> --out ${CMAKE_CURRENT_BINARY_DIR}/viz_serve)
set_tests_properties(viz_serve PROPERTIES TIMEOUT 120)

# `stability eval --json` against scikit-learn and SciPy (skipped, exit 77, without them).
add_test(NAME learning_metrics_sklearn COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/learning/metrics_sklearn_test.py
  --cli $<TARGET_FILE:tactigrasp_cli> --out ${CMAKE_CURRENT_BINARY_DIR}/metrics_sklearn)
set_tests_properties(learning_metrics_sklearn PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The batch commands as 2 and 3 MPI ranks (oversubscribed on 2 cores) write what one process
# writes, also after resuming (tests/mpi/ranks_test.py); the benchmark and the experiments,
# which have nothing to resume, the same (tests/cli/determinism_test.py --ranks); only in a
# build with MPI.
if(TG_WITH_MPI)
  foreach(command dataset experience lift-batch run)
    foreach(np 2 3)
      add_test(NAME mpi_${command}_np${np}
        COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/ranks_test.py ${command} --np ${np}
                --cli $<TARGET_FILE:tactigrasp_cli> --mpirun ${MPIEXEC_EXECUTABLE} --source ${PROJECT_SOURCE_DIR}
                --out ${CMAKE_CURRENT_BINARY_DIR}/mpi)
      set_tests_properties(mpi_${command}_np${np} PROPERTIES TIMEOUT 300 LABELS mpi)
    endforeach()
  endforeach()
  foreach(command bench-planners adjust patches lift-vs-quality)
    foreach(np 2 3)
      add_test(NAME mpi_${command}_np${np}
        COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism_test.py ${command} --ranks ${np}
                --mpirun ${MPIEXEC_EXECUTABLE} --cli $<TARGET_FILE:tactigrasp_cli> --source ${PROJECT_SOURCE_DIR}
                --out ${CMAKE_CURRENT_BINARY_DIR}/mpi)
      set_tests_properties(mpi_${command}_np${np} PROPERTIES TIMEOUT 300 LABELS mpi)
    endforeach()
  endforeach()
endif()

# Every batch, benchmark and experiment command writes the same files at 1 and 2 threads,
# but for its declared wall-time fields (tests/cli/determinism_test.py, one table of them).
foreach(command dataset experience lift-batch run bench-planners adjust patches lift-vs-quality stability-train)
  add_test(NAME determinism_${command}
    COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism_test.py ${command}
            --cli $<TARGET_FILE:tactigrasp_cli> --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/determinism)
  set_tests_properties(determinism_${command} PROPERTIES TIMEOUT 300 LABELS determinism)
endforeach()

# Batch jobs killed (SIGKILL) at 20 moments and resumed, and run into a full disk, end with
# the files of an uninterrupted run.
foreach(job dataset experience run lift_batch)
  add_test(NAME kill_resume_${job} COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_resume_test.py
    $<TARGET_FILE:tactigrasp_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_${job} ${job})
  set_tests_properties(kill_resume_${job} PROPERTIES TIMEOUT 300)
endforeach()

# The generalization suite on two of its objects, one pose error each: the report's sections
# and the failure taxonomy's counts (against trials.csv and the rules applied to traces.csv).
add_test(NAME generalization_small COMMAND ${TG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/generalization_test.py
  $<TARGET_FILE:tactigrasp_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generalization_small)
set_tests_properties(generalization_small PROPERTIES TIMEOUT 120)

# The CLI tests run the tactigrasp binary.
if(TARGET test_cli)
  add_dependencies(test_cli tactigrasp_cli)
endif()

# The committed reference pages of the problem-file formats equal what the schemas generate.
foreach(page adjust-spec closed-loop-problem dataset-spec experience-spec hand-force-limits lift-batch-spec lift-options patches-spec planner-benchmark-spec robustness)
  add_test(NAME reference_${page} COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:tactigrasp_cli> -DPAGE=${page}
    -DDOC=${PROJECT_SOURCE_DIR}/docs/reference/${page}.md -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reference_${page}.md
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
endforeach()

# The installed package: the example built against it, the CLI moved with the source hidden.
add_test(NAME install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} ${CMAKE_COMMAND})
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 600)
