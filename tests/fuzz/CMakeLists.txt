# Fuzzing the robot link's frame decoder (README.md here). The checked-in corpus is replayed as a
# plain ctest test with any compiler; the libFuzzer executables are built only with LADDER_FUZZ=ON
# and clang (scripts/fuzz configures build/fuzz that way).
option(LADDER_FUZZ "Build the libFuzzer executables of tests/fuzz (clang only)" OFF)

# The corpus replay: the fuzz target's LLVMFuzzerTestOneInput run on every seed by a plain main().
add_executable(frame_decoder_corpus_test replay_main.cc frame_decoder_fuzz.cc)
target_link_libraries(frame_decoder_corpus_test PRIVATE ladder_robot_link)
add_test(NAME frame_decoder_corpus_test
         COMMAND frame_decoder_corpus_test ${CMAKE_CURRENT_SOURCE_DIR}/corpus/frame_decoder)
set_tests_properties(frame_decoder_corpus_test PROPERTIES LABELS fuzz)

# Writes the named seed inputs of corpus/frame_decoder (built on request only).
add_executable(frame_decoder_corpus_gen EXCLUDE_FROM_ALL make_frame_corpus.cc)
target_link_libraries(frame_decoder_corpus_gen PRIVATE ladder_robot_link)

if(LADDER_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # -fsanitize=fuzzer adds libFuzzer's main() and instruments this file; the libraries are
    # instrumented only if CMAKE_CXX_FLAGS holds -fsanitize=fuzzer-no-link (scripts/fuzz sets it).
    if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
      message(WARNING "LADDER_FUZZ: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link, so libFuzzer "
                      "gets no coverage of the code under test; use scripts/fuzz")
    endif()
    add_executable(fuzz_frame_decoder frame_decoder_fuzz.cc)
    target_compile_options(fuzz_frame_decoder PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_frame_decoder PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_frame_decoder PRIVATE ladder_robot_link)
  else()
    message(WARNING "LADDER_FUZZ needs clang (the compiler is ${CMAKE_CXX_COMPILER_ID}); only the "
                    "corpus replay tests are built")
  endif()
endif()
