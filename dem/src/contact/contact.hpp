#pragma once
// Umbrella header of the contact library (paper Section 3). See
// docs/contact.md for every convention.
#include "contact/contact_geometry.hpp"
#include "contact/distribute.hpp"
#include "contact/joints.hpp"
#include "contact/kernel.hpp"
#include "fiberdem/contact/normal_laws.hpp"
#include "contact/segment_distance.hpp"
#include "fiberdem/contact/types.hpp"
#include "contact/wall_line.hpp"
