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
