#pragma once
// The AFF/NFF surface model (aff-format.md §3.4, §7).

#include <string>

#include "lvbrt/scene/color.h"

namespace lvbrt {

struct Material {
  Rgb ambient{0.2f, 0.2f, 0.2f};
  Rgb diffuse{0.8f, 0.8f, 0.8f};
  Rgb specular{0, 0, 0};
  float shininess = 0;      ///< Phong exponent as written in the file (0..255 in BART)
  float transmittance = 0;  ///< T: share of light passing through; T > 0 means two-sided
  float ior = 1;            ///< index of refraction; the loader maps ior <= 0 to 1

  friend bool operator==(const Material&, const Material&) = default;

  /// NFF `f r g b Kd Ks shine T ior`: diffuse = Kd·rgb, specular = Ks·(1,1,1), ambient = diffuse.
  static Material from_nff(Rgb color, float kd, float ks, float shine, float t, float ior);
};

inline Material Material::from_nff(Rgb color, float kd, float ks, float shine, float t,
                                   float index) {
  Material m;
  m.diffuse = color * kd;
  m.ambient = m.diffuse;
  m.specular = Rgb{ks, ks, ks};
  m.shininess = shine;
  m.transmittance = t;
  m.ior = index;
  return m;
}

}  // namespace lvbrt
