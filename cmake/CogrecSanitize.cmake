# COGREC_SANITIZE: every target of this tree built with AddressSanitizer and
# UndefinedBehaviorSanitizer (clang), any report fatal. COGREC_FUZZ: also coverage for libFuzzer
# (-fsanitize=fuzzer-no-link), so that the fuzz/ targets, linked with -fsanitize=fuzzer, are
# guided through the libraries. The run-time options (leak suppressions for the GL drivers) are set
# by scripts/test-sanitized; docs/hardening.md says how to run a single test or fuzzer by hand.
if(COGREC_FUZZ AND NOT COGREC_SANITIZE)
  message(FATAL_ERROR "COGREC_FUZZ=ON needs COGREC_SANITIZE=ON (configure with "
                      "-DCOGREC_SANITIZE=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
endif()
if(COGREC_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COGREC_SANITIZE=ON needs clang (libFuzzer and the sanitizers' runtime come "
                        "with Debian's clang and libclang-rt-14-dev): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, as "
                        "scripts/test-sanitized does; this compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(cogrec_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_options(${cogrec_sanitizers} -fno-omit-frame-pointer)
  add_compile_definitions(COGREC_SANITIZE=1)
  add_link_options(${cogrec_sanitizers})
  if(COGREC_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

# The tests run under the sanitizers: the gtest binaries named in COGREC_SANITIZE_SUBSET
# (tests/CMakeLists.txt) get the label `sanitize`, and the target `sanitize_subset` builds them,
# the binaries they run and the fuzzers, not the whole tree.
define_property(GLOBAL PROPERTY COGREC_SANITIZE_TARGETS
  BRIEF_DOCS "targets that the tests labelled sanitize need"
  FULL_DOCS "see cmake/CogrecSanitize.cmake")
function(cogrec_sanitize_needs)
  set_property(GLOBAL APPEND PROPERTY COGREC_SANITIZE_TARGETS ${ARGN})
endfunction()
function(cogrec_add_sanitize_subset_target)
  get_property(targets GLOBAL PROPERTY COGREC_SANITIZE_TARGETS)
  add_custom_target(sanitize_subset)
  if(targets)
    list(REMOVE_DUPLICATES targets)
    add_dependencies(sanitize_subset ${targets})
  endif()
endfunction()
