# Fuzz targets (README.md here): the robot link's frame decoder, the config loader, --set and
# --param overrides, the [sweep] grammar, the [run] record filter, the openers of the results DB
# and the read-only guard of `ladder query`. Each target's checked-in
# corpus is replayed as a plain ctest test with any compiler; the libFuzzer executables are built
# only with LADDER_FUZZ=ON and clang (scripts/fuzz configures build/fuzz that way).
option(LADDER_FUZZ "Build the libFuzzer executables of tests/fuzz (clang only)" OFF)

set(LADDER_FUZZ_EXECUTABLES OFF)
if(LADDER_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # -fsanitize=fuzzer adds libFuzzer's main() and instruments the target's files; the libraries
    # are instrumented only if CMAKE_CXX_FLAGS holds -fsanitize=fuzzer-no-link (scripts/fuzz sets
    # it).
    if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
      message(WARNING "LADDER_FUZZ: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link, so libFuzzer "
                      "gets no coverage of the code under test; use scripts/fuzz")
    endif()
    set(LADDER_FUZZ_EXECUTABLES ON)
    # toml++'s own known undefined behaviour is left out of UBSan's checks
    # (toml_ubsan_ignorelist.txt).
    set_source_files_properties(toml_instrumented.cc PROPERTIES COMPILE_OPTIONS
      "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/toml_ubsan_ignorelist.txt")
  else()
    message(WARNING "LADDER_FUZZ needs clang (the compiler is ${CMAKE_CXX_COMPILER_ID}); only the "
                    "corpus replay tests are built")
  endif()
endif()

# ladder_fuzz_target(<name> SOURCES <file>... LIBRARIES <target>... [FIXTURES] [TOML])
# defines, for the target whose LLVMFuzzerTestOneInput is in SOURCES:
#   <name>_corpus_test  SOURCES with replay_main.cc: runs every file of corpus/<name>; a ctest test
#                       (label fuzz), always built;
#   fuzz_<name>         the libFuzzer executable, built with LADDER_FUZZ and clang only.
# FIXTURES: the target loads the engine's test-fixture plugins; LADDER_FIXTURE_ROOT is passed to it
#   and ladder_test_fixtures is built first.
# TOML: the engine code under test parses TOML, so fuzz_<name> also compiles toml++'s
#   implementation (toml_instrumented.cc) for libFuzzer to see coverage inside the parser.
function(ladder_fuzz_target name)
  cmake_parse_arguments(ARG "FIXTURES;TOML" "" "SOURCES;LIBRARIES" ${ARGN})
  set(executables ${name}_corpus_test)
  add_executable(${name}_corpus_test replay_main.cc ${ARG_SOURCES})
  if(LADDER_FUZZ_EXECUTABLES)
    add_executable(fuzz_${name} ${ARG_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer
      "-fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/harness_coverage_ignorelist.txt")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    if(ARG_TOML)
      target_sources(fuzz_${name} PRIVATE toml_instrumented.cc)
      target_link_libraries(fuzz_${name} PRIVATE tomlplusplus::tomlplusplus)
    endif()
    list(APPEND executables fuzz_${name})
  endif()
  foreach(exe IN LISTS executables)
    target_link_libraries(${exe} PRIVATE ${ARG_LIBRARIES})
    if(ARG_FIXTURES)
      if(NOT LADDER_FIXTURE_ROOT)
        message(FATAL_ERROR "ladder_fuzz_target(${name} FIXTURES): LADDER_FIXTURE_ROOT is not set "
                            "(engine/test/CMakeLists.txt sets it)")
      endif()
      target_compile_definitions(${exe} PRIVATE LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
      add_dependencies(${exe} ladder_test_fixtures)
    endif()
  endforeach()
  add_test(NAME ${name}_corpus_test
           COMMAND ${name}_corpus_test ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${name}_corpus_test PROPERTIES LABELS fuzz)
endfunction()

ladder_fuzz_target(frame_decoder SOURCES frame_decoder_fuzz.cc LIBRARIES ladder_robot_link)
ladder_fuzz_target(config_loader SOURCES config_loader_fuzz.cc LIBRARIES ladder_engine
                   FIXTURES TOML)
ladder_fuzz_target(set_parser SOURCES set_parser_fuzz.cc LIBRARIES ladder_engine FIXTURES TOML)
ladder_fuzz_target(sweep_grammar SOURCES sweep_grammar_fuzz.cc
                   LIBRARIES ladder_engine tomlplusplus::tomlplusplus TOML)
ladder_fuzz_target(record_filter SOURCES record_filter_fuzz.cc LIBRARIES ladder_engine)
ladder_fuzz_target(results_db SOURCES results_db_fuzz.cc LIBRARIES ladder_engine SQLite::SQLite3)
ladder_fuzz_target(query_guard SOURCES query_guard_fuzz.cc LIBRARIES ladder_engine SQLite::SQLite3)

# The generators of the named seed inputs (built on request only): corpus/frame_decoder, the
# corpora of the text targets, and those of the DB targets (real DBs, written by a sweep of the
# test-fixture plugins, and their damaged copies; SQL for the query guard).
add_executable(frame_decoder_corpus_gen EXCLUDE_FROM_ALL make_frame_corpus.cc)
target_link_libraries(frame_decoder_corpus_gen PRIVATE ladder_robot_link)
add_executable(text_corpus_gen EXCLUDE_FROM_ALL make_text_corpus.cc)
add_executable(db_corpus_gen EXCLUDE_FROM_ALL make_db_corpus.cc)
target_link_libraries(db_corpus_gen PRIVATE ladder_engine SQLite::SQLite3)
target_compile_definitions(db_corpus_gen PRIVATE LADDER_FIXTURE_ROOT="${LADDER_FIXTURE_ROOT}")
add_dependencies(db_corpus_gen ladder_test_fixtures)
