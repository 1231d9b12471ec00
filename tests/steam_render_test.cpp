// Steam in the tea look, for real on Mesa (headless EGL): a cloud of mist over the cup brightens the
// pixels where it stands against the room's darker wainscot, more with more mist and most when the sun is
// behind it (droplets scatter forwards); it hides behind the cup and shows in front of it (the march
// stops at the scene's depth); and nothing in the frame is non-finite, with no GL error. The sphere view
// colours by the heat effect's temperature.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene_renderer.h"
#include "sph/air_field.h"
#include "tea_scenes.h"

namespace sph::gl {
namespace {

constexpr int kW = 320, kH = 240;

/// A grid over the cup holding a ball of mist of inDensity [kg/m^3], radius 1.5 cm, centred at inCentre.
AirField mistBall(Vec3 inCentre, float inDensity) {
  AirField f;
  f.nx = f.ny = 24, f.nz = 30;
  f.cell = 0.005f;
  f.origin = {-0.06f, -0.06f, 0.0f};
  f.mist.assign(f.cells(), 0.0f);
  f.vapour.assign(f.cells(), 0.0f);
  f.temperature.assign(f.cells(), 20.0f);
  f.solid.assign(f.cells(), 0);
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i)
        if (length(f.centre(i, j, k) - inCentre) < 0.015f) f.mist[f.index(i, j, k)] = inDensity;
  return f;
}

/// Looking level at the cup from -y: behind the steam lies the far wall's wainscot.
OrbitCamera levelCamera() {
  OrbitCamera c;
  c.target = {0.0f, 0.0f, 0.06f};
  c.yaw = -1.5708f;
  c.pitch = 0.05f;
  c.distance = 0.3f;
  return c;
}

struct Frame {
  std::vector<float> rgba;
  bool finite = true;
  int errors = 0;
  /// Mean luminance over a square of half-size inR pixels around a world point.
  double around(Vec3 inP, int inR = 6) const {
    const OrbitCamera cam = levelCamera();
    const glm::vec3 s = glm::project(glm::vec3(inP.x, inP.y, inP.z), cam.view(), cam.projection(float(kW) / kH),
                                     glm::vec4(0, 0, kW, kH));
    double sum = 0.0;
    int n = 0;
    for (int y = int(s.y) - inR; y <= int(s.y) + inR; ++y)
      for (int x = int(s.x) - inR; x <= int(s.x) + inR; ++x) {
        if (x < 0 || y < 0 || x >= kW || y >= kH) continue;
        const float* p = rgba.data() + 4 * (std::size_t(y) * kW + x);
        sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2], ++n;
      }
    return n > 0 ? sum / n : 0.0;
  }
};

/// The tea look of the cup with tea in it and the given air (or none), sun towards inSun.
Frame render(const AirField* inAir, glm::vec3 inSun) {
  auto ctx = Context::createHeadless(kW, kH, false);
  EXPECT_TRUE(ctx.ok()) << ctx.message();
  auto world = test::makeWorld(test::cupScene(0.02f, true));
  auto r = SceneRenderer::create(*world);
  EXPECT_TRUE(r.ok()) << r.message();
  r.value()->setAir(inAir);
  const float radius = 0.5f * world->scene().fluid.spacing;
  r.value()->render(*ctx.value(), levelCamera(), world->particles(), radius, test::teaView(), "");
  r.value()->realistic()->setSun(inSun, {2.6f, 2.45f, 2.25f});
  r.value()->render(*ctx.value(), levelCamera(), world->particles(), radius, test::teaView(), "");
  Frame f;
  const RenderTarget& hdr = r.value()->realistic()->hdr();
  EXPECT_EQ(hdr.width(), kW);
  f.rgba.resize(std::size_t(kW) * kH * 4);
  glGetTextureImage(hdr.colour(), 0, GL_RGBA, GL_FLOAT, GLsizei(f.rgba.size() * sizeof(float)), f.rgba.data());
  for (float v : f.rgba) f.finite = f.finite && std::isfinite(v);
  f.errors = ctx.value()->errorCount();
  return f;
}

const glm::vec3 kSunAside{-0.35f, -0.55f, 0.76f};   // the look's own sun: behind the camera, to the side
const glm::vec3 kSunBehind{0.0f, 0.85f, 0.53f};     // behind the steam, as seen from the camera

TEST(SteamLook, MistOverTheCupBrightensTheWallBehindIt) {
  const Vec3 above{0.0f, 0.0f, 0.10f};
  const AirField thin = mistBall(above, 0.003f), thick = mistBall(above, 0.03f);
  const Frame none = render(nullptr, kSunAside), a = render(&thin, kSunAside), b = render(&thick, kSunAside);
  for (const Frame* f : {&none, &a, &b}) {
    EXPECT_EQ(f->errors, 0);
    EXPECT_TRUE(f->finite);
  }
  const double l0 = none.around(above), l1 = a.around(above), l2 = b.around(above);
  std::printf("over the cup: luminance %.4f without steam, %.4f thin, %.4f thick\n", l0, l1, l2);
  EXPECT_GT(l1, l0 * 1.02) << "thin mist should show against the wainscot";
  EXPECT_GT(l2, l1 * 1.05) << "more mist, brighter";
  // Away from the mist the frame is the same.
  const Vec3 aside{0.08f, 0.0f, 0.10f};
  EXPECT_NEAR(b.around(aside), none.around(aside), 1e-3 * none.around(aside) + 1e-4);
}

TEST(SteamLook, DropletsScatterTheSunForwards) {
  const Vec3 above{0.0f, 0.0f, 0.10f};
  const AirField mist = mistBall(above, 0.01f);
  const Frame asideNone = render(nullptr, kSunAside), aside = render(&mist, kSunAside);
  const Frame behindNone = render(nullptr, kSunBehind), behind = render(&mist, kSunBehind);
  const double gainAside = aside.around(above) - asideNone.around(above);
  const double gainBehind = behind.around(above) - behindNone.around(above);
  std::printf("mist's added luminance: %.4f with the sun aside, %.4f with the sun behind it\n", gainAside, gainBehind);
  EXPECT_GT(gainBehind, 3.0 * gainAside) << "a backlit cloud glows (Henyey-Greenstein, g = 0.75)";
}

TEST(SteamLook, MistBehindTheCupIsHiddenAndInFrontOfItShows) {
  // The cup's wall seen from the camera, at 3 cm height: mist 4 cm behind it, then 4 cm in front of it.
  const Vec3 wall{0.0f, -0.035f, 0.03f};
  const AirField behind = mistBall({0.0f, 0.03f, 0.03f}, 0.05f), front = mistBall({0.0f, -0.055f, 0.03f}, 0.05f);
  const Frame none = render(nullptr, kSunAside), b = render(&behind, kSunAside), f = render(&front, kSunAside);
  const double l0 = none.around(wall, 3), lb = b.around(wall, 3), lf = f.around(wall, 3);
  std::printf("the cup's wall: luminance %.4f bare, %.4f with mist behind, %.4f with mist in front\n", l0, lb, lf);
  EXPECT_NEAR(lb, l0, 1e-3 * l0) << "mist behind the porcelain must not show through it";
  EXPECT_GT(std::abs(lf - l0), 0.02 * l0) << "mist in front of the porcelain must change it";
}

TEST(SteamLook, SpheresColourByTheTeasTemperature) {
  // Two blocks at 85 and 20 deg C with heat listed: the sphere view's value is each particle's
  // temperature, and its range the two blocks'.
  SceneDesc s = sph::test::blockScene({0, 0, 0}, {0.02f, 0.02f, 0.01f}, 0.005f);
  s.blocks[0].temperature = 85.0f;
  s.blocks.push_back({{0.03f, 0, 0}, {0.05f, 0.02f, 0.01f}, {0, 0, 0}});
  s.blocks[1].temperature = 20.0f;
  s.effects.push_back({"heat", {}});
  auto world = test::makeWorld(s);
  const ParticleStore& p = world->particles();
  std::vector<SphereInstance> out(p.size());
  const glm::vec2 range = SphereRenderer::writeInstances(world->pool(), p, ColourBy::Temperature,
                                                         std::as_writable_bytes(std::span(out)));
  EXPECT_FLOAT_EQ(range.x, 20.0f);
  EXPECT_FLOAT_EQ(range.y, 85.0f);
  for (uint32_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(out[i].value, p.floats(ParticleStore::kPosX)[i] < 0.025f ? 85.0f : 20.0f) << i;
}

}  // namespace
}  // namespace sph::gl
