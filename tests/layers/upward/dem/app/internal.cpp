// Fixture of the ctest library_layers_refuses_upward: an app may not include
// an internal header (scripts/check_layers.py must report this line).
#include "model/upward.cpp"
