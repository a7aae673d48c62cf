#include "lvbrt/render/render_stats.h"

#include <algorithm>

namespace lvbrt {

LightStats& LightStats::operator+=(const LightStats& o) {
  tests += o.tests;
  facing_away += o.facing_away;
  traced += o.traced;
  occluded += o.occluded;
  decided_lit += o.decided_lit;
  decided_occluded += o.decided_occluded;
  cache_hits += o.cache_hits;
  return *this;
}

PhaseTimes& PhaseTimes::operator+=(const PhaseTimes& o) {
  primary += o.primary;
  secondary += o.secondary;
  shadow += o.shadow;
  shading += o.shading;
  return *this;
}

LightStats RenderStats::shadow_totals() const {
  LightStats sum;
  for (const LightStats& l : lights) sum += l;
  return sum;
}

RenderStats& RenderStats::operator+=(const RenderStats& o) {
  primary_rays += o.primary_rays;
  primary_hits += o.primary_hits;
  reflection_rays += o.reflection_rays;
  reflection_hits += o.reflection_hits;
  refraction_rays += o.refraction_rays;
  refraction_hits += o.refraction_hits;
  total_internal_reflections += o.total_internal_reflections;
  cut_off += o.cut_off;
  depth_limited += o.depth_limited;
  if (lights.size() < o.lights.size()) lights.resize(o.lights.size());
  for (std::size_t i = 0; i < o.lights.size(); ++i) lights[i] += o.lights[i];
  times += o.times;
  return *this;
}

}  // namespace lvbrt
