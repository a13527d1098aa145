# One libFuzzer program for every op of the registry (built by fuzz/build.sh, OSS-Fuzz style,
# with clang). The op is chosen by the program's name, <op>_fuzzer: build.sh asks the program
# for the registry's op list (SIGHTLINE_FUZZ_LIST_OPS=1) and links one name per op, so a new
# op gets its target without any change here.
set(SIGHTLINE_FUZZING_ENGINE "-fsanitize=fuzzer" CACHE STRING "Flags that link the fuzzing engine ($LIB_FUZZING_ENGINE)")
add_executable(sightline-op-fuzz op_fuzzer.cpp)
target_link_libraries(sightline-op-fuzz PRIVATE sightline_engine)
separate_arguments(engine_flags UNIX_COMMAND "${SIGHTLINE_FUZZING_ENGINE}")
target_link_options(sightline-op-fuzz PRIVATE ${engine_flags})
if(DEFINED ENV{OUT})
  set_target_properties(sightline-op-fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY $ENV{OUT})
endif()
