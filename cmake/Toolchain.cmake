# Link with lld when available: linking against deal.II with ld.bfd takes
# ~50 s (Release) to ~230 s (Debug); lld takes 2-3 s (docs/toolchain notes).
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" FIBERDEM_HAVE_LLD)
if(FIBERDEM_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
find_program(FIBERDEM_CCACHE ccache)
if(FIBERDEM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FIBERDEM_CCACHE})
endif()
# The Python with numpy/matplotlib is Debian's, not the first one on PATH.
find_program(FIBERDEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
# Instruction set. FIBERDEM_ARCH=auto compiles for x86-64-v3 (AVX2, 2013 on)
# when the build machine runs it, else for the compiler's default; "none"
# keeps the default; any other value is passed to -march. -ffp-contract=off
# always: no fused multiply-add, so every result is bitwise the same whatever
# the instruction set (checked on the bench bed: identical checkpoints; the
# x86-64-v3 build is ~5 % faster, docs/performance.md).
set(FIBERDEM_ARCH "auto" CACHE STRING "Target -march for all code: auto, none, or a -march value")
add_compile_options(-ffp-contract=off)
if(FIBERDEM_ARCH STREQUAL "auto")
  include(CheckCXXSourceRuns)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=x86-64-v3" FIBERDEM_CXX_HAS_V3)
  if(FIBERDEM_CXX_HAS_V3)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                          FIBERDEM_CPU_RUNS_V3)
  endif()
  if(FIBERDEM_CPU_RUNS_V3)
    add_compile_options(-march=x86-64-v3)
    message(STATUS "fiberdem: -march=x86-64-v3 (this machine runs it; FIBERDEM_ARCH=none to disable)")
  endif()
elseif(NOT FIBERDEM_ARCH STREQUAL "none")
  add_compile_options(-march=${FIBERDEM_ARCH})
endif()
