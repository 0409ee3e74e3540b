# Google Benchmark programs: bench/<name>.cpp -> build/bin/bench_<name>.
function(tg_bench name)
  cmake_parse_arguments(B "" "" "DEPS" ${ARGN})
  add_executable(bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE tactigrasp::tactigrasp benchmark::benchmark ${B_DEPS})
  target_compile_options(bench_${name} PRIVATE ${TG_WARNINGS})
  target_compile_definitions(bench_${name} PRIVATE TG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

foreach(b autograsp experience explore robust_quality throughput warm_start)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${b}.cpp)
    tg_bench(${b})
  endif()
endforeach()
# The stability benchmark's baseline is libsvm's own decision function.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tactile.cpp)
  tg_bench(tactile DEPS tg_libsvm)
endif()
# Qhull is a bench-only baseline; the library never links it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/quality.cpp)
  find_package(Qhull REQUIRED)
  tg_bench(quality DEPS Qhull::qhull_r CGAL::CGAL)
endif()
