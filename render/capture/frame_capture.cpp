// PBO readback, PNG and MP4 writing.
#include "capture/frame_capture.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace sph::gl {

Image readFramebuffer(GLuint inFbo, int inWidth, int inHeight) {
  Image img;
  img.width = inWidth;
  img.height = inHeight;
  const std::size_t bytes = std::size_t(inWidth) * inHeight * 4;
  GLuint pbo = 0;
  glCreateBuffers(1, &pbo);
  glNamedBufferStorage(pbo, GLsizeiptr(bytes), nullptr, GL_MAP_READ_BIT);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, inFbo);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, inWidth, inHeight, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  const auto* src = static_cast<const unsigned char*>(glMapNamedBufferRange(pbo, 0, GLsizeiptr(bytes), GL_MAP_READ_BIT));
  img.rgba.resize(bytes);
  if (src != nullptr) {
    // GL's rows go bottom-up; images go top-down.
    const std::size_t row = std::size_t(inWidth) * 4;
    for (int y = 0; y < inHeight; ++y) std::memcpy(img.rgba.data() + row * y, src + row * (inHeight - 1 - y), row);
    glUnmapNamedBuffer(pbo);
  }
  glDeleteBuffers(1, &pbo);
  return img;
}

Result<bool> writePng(const std::string& inPath, const Image& inImage) {
  if (!stbi_write_png(inPath.c_str(), inImage.width, inImage.height, 4, inImage.rgba.data(), inImage.width * 4))
    return Errors{inPath + ": cannot write the PNG (check the folder and free space)"};
  return true;
}

bool haveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

FrameCapture::~FrameCapture() { close(); }

Result<bool> FrameCapture::open(const std::string& inDir, int inWidth, int inHeight, float inFps,
                                const std::string& inMp4) {
  std::error_code ec;
  if (!inDir.empty()) std::filesystem::create_directories(inDir, ec);
  if (ec) return Errors{inDir + ": cannot create the output folder (" + ec.message() + ")"};
  m_dir = inDir;
  m_width = inWidth;
  m_height = inHeight;
  if (!inMp4.empty()) {
    const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgba -s " + std::to_string(inWidth) + "x" +
                            std::to_string(inHeight) + " -r " + std::to_string(inFps) +
                            " -i - -c:v libx264 -pix_fmt yuv420p -crf 20 '" + inMp4 + "'";
    m_ffmpeg = popen(cmd.c_str(), "w");
    if (m_ffmpeg == nullptr) return Errors{inMp4 + ": could not start ffmpeg"};
  }
  return true;
}

Result<bool> FrameCapture::write(const Image& inImage, int inFrame) {
  if (!m_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", inFrame);
    if (auto ok = writePng(m_dir + name, inImage); !ok) return ok;
  }
  if (m_ffmpeg != nullptr && std::fwrite(inImage.rgba.data(), 1, inImage.rgba.size(), m_ffmpeg) != inImage.rgba.size())
    return Errors{"ffmpeg stopped accepting frames (see its message above)"};
  return true;
}

std::string FrameCapture::close() {
  if (m_ffmpeg == nullptr) return "";
  const int status = pclose(m_ffmpeg);
  m_ffmpeg = nullptr;
  return status == 0 ? "" : "ffmpeg exited with status " + std::to_string(status);
}

}  // namespace sph::gl
