// FrameCapture: reads the current framebuffer back through a pixel-buffer object and writes numbered PNGs
// (stb_image_write), and, when ffmpeg is on the PATH, pipes the same frames into an H.264 MP4.
#pragma once

#include <glad/gl.h>

#include <cstdio>
#include <string>
#include <vector>

#include "sph/result.h"

namespace sph::gl {

/// RGBA8 pixels of one frame, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

/// Reads the framebuffer inFbo (0 = window) into an image.
Image readFramebuffer(GLuint inFbo, int inWidth, int inHeight);
/// Writes an image as PNG.
Result<bool> writePng(const std::string& inPath, const Image& inImage);
/// Whether an ffmpeg executable is on the PATH.
bool haveFfmpeg();

/// Writes frame_NNNNN.png files and optionally an MP4.
class FrameCapture {
 public:
  ~FrameCapture();
  /// inMp4 empty: PNG only; inDir empty: the MP4 only. Fails if the folder cannot be created.
  Result<bool> open(const std::string& inDir, int inWidth, int inHeight, float inFps, const std::string& inMp4);
  Result<bool> write(const Image& inImage, int inFrame);
  /// Finishes the MP4 (waits for ffmpeg); returns its exit status message, empty when fine.
  std::string close();

 private:
  std::string m_dir;
  std::FILE* m_ffmpeg = nullptr;
  int m_width = 0, m_height = 0;
};

}  // namespace sph::gl
