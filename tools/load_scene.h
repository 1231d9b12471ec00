// How the three programs load their scene: the loader's errors printed (each names the file and the
// place), its warnings printed, --duration applied. One definition, so they behave alike.
#pragma once

#include <cstdio>
#include <optional>
#include <string>

#include "cli_options.h"
#include "io/scene_loader.h"

namespace sph::cli {

/// The scene of inOptions, or nothing after printing why (the caller exits with kBadInput).
inline std::optional<SceneDesc> loadSceneOrReport(const CommonOptions& inOptions) {
  auto scene = loadScene(inOptions.scene);
  if (!scene) {
    std::fputs(scene.message().c_str(), stderr);
    return std::nullopt;
  }
  for (const std::string& w : scene.value().warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (inOptions.duration > 0) scene.value().duration = static_cast<float>(inOptions.duration);
  return std::move(scene.value());
}

}  // namespace sph::cli
