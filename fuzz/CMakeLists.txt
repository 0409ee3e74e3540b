# The fuzz targets (fuzz_<name>.cpp, one LLVMFuzzerTestOneInput each). Each links the
# lowest module holding its reader (name:module).
#  - TG_BUILD_FUZZ: libFuzzer executables bin/fuzz_<name> (the library is built with ASan,
#    UBSan and the fuzzer's coverage instrumentation by the top-level CMakeLists.txt);
#    `make fuzz` runs them.
#  - TG_BUILD_TESTS: bin/fuzz_replay_<name> and the ctest test fuzz_replay_<name>, which
#    runs the committed seeds and every input that ever failed through the same code.
set(TG_FUZZ_TARGETS mesh:tg_geometry hand:tg_hand wrench:tg_quality grasp:tg_sim patches:tg_planning
  sqlite:tg_experience spec:tg_experiments cli:tg_cli)
if(TG_BUILD_FUZZ)
  add_custom_target(fuzz_all)
endif()
foreach(entry ${TG_FUZZ_TARGETS})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 t)
  list(GET entry 1 module)
  set(exes "")
  if(TG_BUILD_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${t})
    list(APPEND exes fuzz_${t})
  endif()
  if(TG_BUILD_TESTS)
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
    list(APPEND exes fuzz_replay_${t})
    add_test(NAME fuzz_replay_${t} COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
      ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 300)
  endif()
  foreach(exe ${exes})
    target_link_libraries(${exe} PRIVATE ${module})
    target_compile_options(${exe} PRIVATE ${TG_WARNINGS})
  endforeach()
endforeach()
