# Project code is warning-free under these flags; third-party headers are
# SYSTEM includes so their warnings do not count.
add_library(fiberdem_warnings INTERFACE)
target_compile_options(fiberdem_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wconversion -Wsign-conversion
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Wduplicated-cond
  -Wduplicated-branches -Wlogical-op -Wuseless-cast)
