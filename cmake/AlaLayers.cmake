# One static library per layer folder. `ala_layer(TARGET FOLDER [RECURSE] [PROGRAM] LINKS ...)`
# globs the folder's .cpp files (not main.cpp), gives the target the project's include root (the
# source tree when building, include/ once installed), the build options every layer shares, and
# the links that match its includes. A PROGRAM layer (bench/, the pieces of ala-bench) is not
# exported nor installed, and its *_test.cpp files belong to the test suite, not to the library.
# The arrows between layers are checked by the Layering.* tests (tests/project/layering_test.cpp),
# so a link here that has no include behind it, or an include with no link, shows up.

# Options every target of the project carries. -ffp-contract=off is PUBLIC on purpose: the
# determinism of the images (same bytes for any thread count) rests on no translation unit
# fusing multiply-adds differently, and inline code in our headers is compiled by whoever
# includes them, an outside project too.
add_library(ala_build_options INTERFACE)
add_library(ala::build_options ALIAS ala_build_options)
target_compile_options(ala_build_options INTERFACE -ffp-contract=off)
target_compile_features(ala_build_options INTERFACE cxx_std_20)

# Warnings are ours, not our users': PRIVATE to each target.
# -Wno-restrict: GCC 12 reports std::string concatenations as overlapping memcpy
# (a false positive, GCC bug 105329), which -Werror would turn into a failed build.
set(ALA_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND ALA_WARNINGS -Wno-restrict)
endif()
option(ALA_WERROR "Treat compiler warnings as errors (CI builds with it)" OFF)
if(ALA_WERROR)
  list(APPEND ALA_WARNINGS -Werror)
endif()

# -DALA_SANITIZE=ON: AddressSanitizer and UndefinedBehaviorSanitizer on every target of the
# build (not of an installed tree), any report fatal; docs/reliability.md. CI: .ci/sanitize.sh.
option(ALA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ALA_SANITIZE)
  set(ALA_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(ala_build_options INTERFACE $<BUILD_INTERFACE:${ALA_SANITIZE_FLAGS}>)
  target_link_options(ala_build_options INTERFACE $<BUILD_INTERFACE:${ALA_SANITIZE_FLAGS}>)
endif()
# -DALA_TSAN=ON (clang): ThreadSanitizer on every target of the build. It sees TBB's own
# synchronisation only when TBB itself is built with it: .ci/tsan.sh builds Debian's oneTBB
# source with -DTBB_SANITIZE=thread and points TBB_DIR at it (docs/reliability.md).
option(ALA_TSAN "Build with ThreadSanitizer (needs a TBB built with it: .ci/tsan.sh)" OFF)
if(ALA_TSAN)
  if(ALA_SANITIZE)
    message(FATAL_ERROR "ALA_TSAN and ALA_SANITIZE cannot be combined: use two build directories")
  endif()
  target_compile_options(ala_build_options INTERFACE $<BUILD_INTERFACE:-fsanitize=thread>)
  target_link_options(ala_build_options INTERFACE $<BUILD_INTERFACE:-fsanitize=thread>)
endif()
# -DALA_FUZZ=ON (clang): the libFuzzer targets of tests/fuzz/ (their replay drivers are always built).
option(ALA_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(ALA_FUZZ)  # coverage instrumentation everywhere, so that libFuzzer sees inside the libraries
  target_compile_options(ala_build_options INTERFACE $<BUILD_INTERFACE:-fsanitize=fuzzer-no-link>)
endif()

set(ALA_EXPORTED_TARGETS ala_build_options)

function(ala_layer target folder)
  cmake_parse_arguments(ARG "RECURSE;PROGRAM" "" "LINKS;PRIVATE_LINKS" ${ARGN})
  if(ARG_RECURSE)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${folder}/*.cpp)
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${folder}/*.cpp)
  endif()
  list(FILTER sources EXCLUDE REGEX "/main\\.cpp$")
  if(ARG_PROGRAM)
    list(FILTER sources EXCLUDE REGEX "_test\\.cpp$")
  endif()
  if(NOT sources)  # a header-only layer
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} INTERFACE ala_build_options ${ARG_LINKS} ${ARG_PRIVATE_LINKS})
    if(NOT ARG_PROGRAM)
      set(ALA_EXPORTED_TARGETS ${ALA_EXPORTED_TARGETS} ${target} PARENT_SCOPE)
    endif()
    return()
  endif()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC ala_build_options ${ARG_LINKS} PRIVATE ${ARG_PRIVATE_LINKS})
  target_compile_options(${target} PRIVATE ${ALA_WARNINGS})
  if(ARG_PROGRAM)
    return()
  endif()
  # The Python module (python/) links the libraries into a shared object: position-independent
  # code then, for the libraries only (the programs are position-independent executables anyway).
  # -fno-semantic-interposition: GCC's -fPIC would otherwise assume that any global function may
  # be replaced at load time and inline none into its callers in the same file, which made the
  # programs a few percent slower; nothing replaces ours.
  if(ALA_PYTHON)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -fno-semantic-interposition)
    endif()
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${target})
  set(ALA_EXPORTED_TARGETS ${ALA_EXPORTED_TARGETS} ${target} PARENT_SCOPE)
endfunction()
