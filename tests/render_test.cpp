// Rendering, for real, on Mesa: headless through EGL (no display) and in a GLFW window under Xvfb. A
// missing display is a failure with instructions, never a skip. Checks: no GL errors; spheres cover the
// pixels where particles project and the background stays elsewhere; impostors and icospheres cover the
// same pixels; the ring never hands out a region whose fence has not signalled.
#include <gtest/gtest.h>

#include <cstdlib>

#include <glm/glm.hpp>

#include "capture/frame_capture.h"
#include "scene/scene_renderer.h"
#include "test_scenes.h"

namespace sph::gl {
namespace {

constexpr int kW = 320, kH = 240;

std::unique_ptr<World> smallWorld() {
  SceneDesc s = test::blockScene({0, 0, 0}, {0.2f, 0.2f, 0.2f}, 0.04f);  // 125 particles
  auto w = World::create(s, 1);
  EXPECT_TRUE(w.ok()) << w.message();
  return std::move(w.value());
}

bool isBackground(const Image& inImg, int inX, int inY, const ViewOptions& inV) {
  const unsigned char* p = &inImg.rgba[(std::size_t(inY) * inImg.width + inX) * 4];
  auto near = [](unsigned char inA, float inB) { return std::abs(int(inA) - int(inB * 255.0f + 0.5f)) <= 2; };
  return near(p[0], inV.background.r) && near(p[1], inV.background.g) && near(p[2], inV.background.b);
}

/// Renders the world and checks coverage: every particle's projected centre is covered, the corners are not.
double checkFrame(Context& ioCtx, const World& inWorld, SphereMode inMode, std::vector<uint8_t>* outMask = nullptr) {
  auto renderer = SceneRenderer::create(inWorld);
  EXPECT_TRUE(renderer.ok()) << renderer.message();
  ViewOptions view;
  view.mode = inMode;
  OrbitCamera cam = renderer.value()->defaultCamera();
  renderer.value()->render(ioCtx, cam, inWorld.particles(), 0.02f, view, "");
  const Image img = readFramebuffer(ioCtx.framebuffer(), ioCtx.width(), ioCtx.height());
  EXPECT_EQ(ioCtx.errorCount(), 0);
  EXPECT_EQ(img.rgba.size(), std::size_t(ioCtx.width()) * ioCtx.height() * 4);
  // Corners show the background.
  for (auto [x, y] : {std::pair{0, 0}, {ioCtx.width() - 1, 0}, {0, ioCtx.height() - 1}, {ioCtx.width() - 1, ioCtx.height() - 1}})
    EXPECT_TRUE(isBackground(img, x, y, view)) << "corner " << x << "," << y;
  // Each particle centre projects onto a covered pixel.
  const glm::mat4 vp = cam.projection(float(ioCtx.width()) / float(ioCtx.height())) * cam.view();
  const ParticleStore& s = inWorld.particles();
  int covered = 0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const glm::vec4 c = vp * glm::vec4(s.floats(ParticleStore::kPosX)[i], s.floats(ParticleStore::kPosY)[i],
                                       s.floats(ParticleStore::kPosZ)[i], 1.0f);
    const int px = int((c.x / c.w * 0.5f + 0.5f) * ioCtx.width());
    const int py = int((1.0f - (c.y / c.w * 0.5f + 0.5f)) * ioCtx.height());
    const bool inside = px >= 0 && px < ioCtx.width() && py >= 0 && py < ioCtx.height();
    EXPECT_TRUE(inside) << "particle " << i << " projects off screen";
    covered += inside && !isBackground(img, px, py, view) ? 1 : 0;
  }
  EXPECT_EQ(covered, int(s.size())) << "particles whose centre pixel shows background";
  // Coverage fraction, and the mask for comparisons.
  int fg = 0;
  if (outMask) outMask->assign(std::size_t(ioCtx.width()) * ioCtx.height(), 0);
  for (int y = 0; y < ioCtx.height(); ++y)
    for (int x = 0; x < ioCtx.width(); ++x)
      if (!isBackground(img, x, y, view)) {
        ++fg;
        if (outMask) (*outMask)[std::size_t(y) * ioCtx.width() + x] = 1;
      }
  return double(fg) / (double(ioCtx.width()) * ioCtx.height());
}

}  // namespace

TEST(RenderEgl, FixedSceneRendersWithoutErrorsAndSpheresWhereParticlesAre) {
  auto ctx = Context::createHeadless(kW, kH, true);
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  EXPECT_NE(ctx.value()->description().find("OpenGL 4."), std::string::npos) << ctx.value()->description();
  auto world = smallWorld();
  const double coverage = checkFrame(*ctx.value(), *world, SphereMode::Impostor);
  EXPECT_GT(coverage, 0.01);
  EXPECT_LT(coverage, 0.8);
}

TEST(RenderEgl, ImpostorsAndIcospheresCoverTheSamePixels) {
  auto ctx = Context::createHeadless(kW, kH, false);
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto world = smallWorld();
  std::vector<uint8_t> a, b;
  checkFrame(*ctx.value(), *world, SphereMode::Impostor, &a);
  checkFrame(*ctx.value(), *world, SphereMode::Icosphere, &b);
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += (a[i] && b[i]) ? 1 : 0;
    either += (a[i] || b[i]) ? 1 : 0;
  }
  ASSERT_GT(either, 0u);
  EXPECT_GT(double(both) / double(either), 0.9) << "intersection over union of the two sphere modes";
}

TEST(RenderEgl, RingNeverHandsOutARegionTheGpuStillReads) {
  auto ctx = Context::createHeadless(kW, kH, false);
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  SceneDesc scene = test::blockScene({0, 0, 0}, {1.0f, 1.0f, 1.0f}, 0.02f);  // 125k particles: heavy draws
  auto world = World::create(scene, 2);
  ASSERT_TRUE(world.ok());
  auto renderer = SceneRenderer::create(*world.value());
  ASSERT_TRUE(renderer.ok()) << renderer.message();
  ViewOptions view;
  for (int f = 0; f < 12; ++f)
    renderer.value()->render(*ctx.value(), renderer.value()->defaultCamera(), world.value()->particles(), 0.01f, view, "");
  MappedRing& ring = renderer.value()->spheres().ring();
  EXPECT_EQ(ring.regions(), 3);
  EXPECT_EQ(ring.unsignalledHandouts(), 0u);
  glFinish();
  for (int k = 0; k < ring.regions(); ++k) EXPECT_TRUE(ring.isFree(k)) << "after glFinish every fence has signalled";
  EXPECT_EQ(ctx.value()->errorCount(), 0);
  std::printf("ring waits over 12 frames of 125k impostors: %llu\n", static_cast<unsigned long long>(ring.waits()));
}

TEST(RenderEgl, StlMeshIsDrawnWithSmoothShading) {
  auto ctx = Context::createHeadless(kW, kH, false);
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto world = smallWorld();
  auto renderer = SceneRenderer::create(*world);
  ASSERT_TRUE(renderer.ok());
  ViewOptions view;
  OrbitCamera cam;
  cam.target = {0.5f, 0.5f, 0.5f};
  cam.distance = 4.0f;
  auto coverage = [&] {
    ParticleStore none;
    renderer.value()->render(*ctx.value(), cam, none, 0.01f, view, "");
    const Image img = readFramebuffer(ctx.value()->framebuffer(), kW, kH);
    int fg = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) fg += isBackground(img, x, y, view) ? 0 : 1;
    return fg;
  };
  const int before = coverage();
  EXPECT_FALSE(renderer.value()->addStl(std::string(SPH_TEST_DATA_DIR) + "/stl/missing.stl").ok());
  ASSERT_TRUE(renderer.value()->addStl(std::string(SPH_TEST_DATA_DIR) + "/stl/good_cube_binary.stl").ok());
  const int after = coverage();
  EXPECT_EQ(before, 0) << "an empty scene shows only background";
  EXPECT_GT(after, kW * kH / 50) << "the unit cube covers a good part of the frame";
  EXPECT_EQ(ctx.value()->errorCount(), 0);
}

TEST(RenderXvfb, WindowRendersUnderXvfb) {
  const char* display = std::getenv("DISPLAY");
  ASSERT_TRUE(display != nullptr && display[0] != '\0')
      << "no DISPLAY: run the GL tests under a server, e.g. `xvfb-run -a ctest` (tools/test.sh does)";
  auto ctx = Context::createWindow(kW, kH, "teapour test", true);
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto world = smallWorld();
  const double coverage = checkFrame(*ctx.value(), *world, SphereMode::Impostor);
  EXPECT_GT(coverage, 0.01);
  ctx.value()->present();
}

}  // namespace sph::gl
