// Fixture of the ctest library_layers_refuses_upward: the model may not
// include the engine (scripts/check_layers.py must report this line).
#include "engine/contact_engine.hpp"
