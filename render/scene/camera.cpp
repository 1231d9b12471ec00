// Orbit camera math.
#include "scene/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace sph::gl {

glm::vec3 OrbitCamera::eye() const {
  const glm::vec3 dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  return target + dir * distance;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 0, 1)); }

glm::mat4 OrbitCamera::projection(float inAspect) const {
  return glm::perspective(fovY, inAspect, 0.01f * distance, 100.0f * distance);
}

void OrbitCamera::orbit(float inDx, float inDy) {
  yaw -= inDx * 0.005f;
  pitch = std::clamp(pitch + inDy * 0.005f, -1.55f, 1.55f);
}

void OrbitCamera::pan(float inDx, float inDy) {
  const glm::vec3 forward = glm::normalize(target - eye());
  const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 0, 1)));
  const glm::vec3 up = glm::cross(right, forward);
  const float scale = distance * 0.0015f;
  target += (-right * inDx + up * inDy) * scale;
}

void OrbitCamera::zoom(float inSteps) { distance = std::clamp(distance * std::pow(0.9f, inSteps), 1e-3f, 1e4f); }

void OrbitCamera::frame(glm::vec3 inLo, glm::vec3 inHi) {
  target = 0.5f * (inLo + inHi);
  const float radius = 0.5f * glm::length(inHi - inLo);
  distance = std::max(1e-2f, radius / std::tan(0.5f * fovY) * 1.1f);
}

}  // namespace sph::gl
