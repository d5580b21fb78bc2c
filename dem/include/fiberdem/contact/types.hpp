#pragma once
// Contact classification shared by geometry, laws, engine and output.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace fiberdem::contact {

// Paper Fig. 3 (fiber-fiber) and Section 3 (element-wall).
enum class ContactType : std::uint8_t {
  hemisphere_hemisphere,  // Eq. 16
  hemisphere_cylinder,    // Eq. 17
  cylinder_parallel,      // Eq. 18
  cylinder_skewed,        // Eqs. 19-21
  wall_parallel,          // Eq. 22
  wall_end,               // Eq. 23
};
inline constexpr int contact_type_count = 6;

inline constexpr std::array<std::string_view, contact_type_count> contact_type_names = {
    "hemisphere_hemisphere", "hemisphere_cylinder", "cylinder_parallel",
    "cylinder_skewed",       "wall_parallel",       "wall_end"};

constexpr std::string_view to_string(ContactType t) {
  return contact_type_names[static_cast<std::size_t>(t)];
}

// Normal-law family (scene key contact.normal_model).
enum class NormalModel : std::uint8_t { geometry_dependent, simplified };
// Tangential-law family (scene key contact.tangential_model).
enum class TangentialModel : std::uint8_t { mindlin, coulomb };

inline constexpr std::array<std::string_view, 2> normal_model_names = {"geometry-dependent",
                                                                       "simplified"};
inline constexpr std::array<std::string_view, 2> tangential_model_names = {"mindlin", "coulomb"};

template <class Enum, std::size_t N>
std::optional<Enum> enum_from_string(const std::array<std::string_view, N>& names,
                                     std::string_view s) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == s) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace fiberdem::contact
