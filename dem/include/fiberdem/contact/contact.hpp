#pragma once
// Umbrella header of the contact library (paper Section 3). See
// docs/contact.md for every convention.
#include "fiberdem/contact/contact_geometry.hpp"
#include "fiberdem/contact/distribute.hpp"
#include "fiberdem/contact/joints.hpp"
#include "fiberdem/contact/kernel.hpp"
#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/contact/segment_distance.hpp"
#include "fiberdem/contact/types.hpp"
#include "fiberdem/contact/wall_line.hpp"
