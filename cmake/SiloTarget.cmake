# Settings every silo target shares, set per target (nothing global):
#  - C++20, exported to the users of the installed libraries (cxx_std_20 PUBLIC);
#  - the project's warnings, as errors when SILO_WERROR is on (scripts/test.sh,
#    and so CI, turns it on);
#  - -ffp-contract=off: no fused multiply-add contraction. Whether a*b+c is
#    rounded once or twice changes the last bits of contact positions, and the
#    deposits (and their golden hashes in tests/core/test_deposition.cpp) follow
#    from every bit. GCC contracts in GNU modes and clang by default whenever the
#    target has FMA (-march=native, aarch64), so without this flag the same seed
#    would give other packings on another compiler or machine.
set(SILO_WARNING_FLAGS -Wall -Wextra)
# GCC 12 reports a false -Wrestrict inside libstdc++ string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND SILO_WARNING_FLAGS -Wno-restrict)
endif()
# Code generation flags of every target. With -fPIC (the static libraries are
# linked into the Python module too) GCC would otherwise not inline functions
# that another object could interpose (docs/python.md measures the difference).
set(SILO_CODEGEN_FLAGS -ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND SILO_CODEGEN_FLAGS -fno-semantic-interposition)
endif()

function(silo_configure_target target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_compile_features(${target} PRIVATE cxx_std_20)
  else()
    target_compile_features(${target} PUBLIC cxx_std_20)
  endif()
  target_compile_options(${target} PRIVATE ${SILO_WARNING_FLAGS} $<$<BOOL:${SILO_WERROR}>:-Werror> ${SILO_CODEGEN_FLAGS})
endfunction()

# A layer library from the *.cpp of its folder (and subfolders given in ARGN):
# target silo_<layer>, alias and export name silo::<layer>, headers found as
# "<layer>/x.h" from the source tree and from an installation (include/silo).
function(silo_add_layer layer)
  set(globs ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(sub ${ARGN})
    list(APPEND globs ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/*.cpp)
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${globs})
  add_library(silo_${layer} STATIC ${sources})
  target_include_directories(silo_${layer} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/silo> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(silo_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(silo::${layer} ALIAS silo_${layer})
  silo_configure_target(silo_${layer})
endfunction()
