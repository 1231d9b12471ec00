// OrbitCamera: yaw, pitch and distance around a target, z up; view and projection matrices (glm).
#pragma once

#include <glm/glm.hpp>

namespace sph::gl {

/// A camera orbiting a target point.
struct OrbitCamera {
  glm::vec3 target{0.0f};
  float yaw = -0.6f;       ///< radians about z
  float pitch = 0.45f;     ///< radians above the xy plane
  float distance = 2.0f;   ///< metres
  float fovY = 0.8f;       ///< radians

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float inAspect) const;
  /// Mouse controls: orbit by pixel deltas, pan in the view plane, zoom by wheel steps.
  void orbit(float inDx, float inDy);
  void pan(float inDx, float inDy);
  void zoom(float inSteps);
  /// Frames an axis-aligned box.
  void frame(glm::vec3 inLo, glm::vec3 inHi);
};

}  // namespace sph::gl
