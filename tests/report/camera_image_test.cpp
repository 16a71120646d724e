// The report's camera image: the intrinsics fitted to an organized cloud's pixel layout are the
// renderer's, pixels are coded by object, thumbnails scale the intrinsics; the page text escapes.
#include "cairn/report/camera_image.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "cairn/core/error.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"
#include "html.h"

namespace cairn::report {
namespace {

perception::PointCloudScene renderedScene(const synthetic::CameraIntrinsics& intrinsics) {
  synthetic::SceneBuilder builder;
  builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.1), 0.0, 0.0);
  builder.addSphereOnTable(0.04, 0.15, 0.05);
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(-0.6, 0.1, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05));
  synthetic::RenderOptions options;
  options.seed = 5;
  PointCloud cloud = synthetic::renderScene(builder.scene(), X_WC, intrinsics, options);
  return perception::makeScene(std::move(cloud), "rendered", perception::SceneLoadOptions{});
}

TEST(CameraImageTest, FitsTheRenderersIntrinsicsAndCodesObjects) {
  synthetic::CameraIntrinsics intrinsics;
  intrinsics.fx = 500.0;
  intrinsics.fy = 510.0;
  intrinsics.cx = 300.0;
  intrinsics.cy = 250.0;
  const perception::PointCloudScene scene = renderedScene(intrinsics);
  ASSERT_EQ(scene.objects.size(), 2u);
  const CameraImage image = cameraImageOf(scene);
  EXPECT_TRUE(image.intrinsics.fitted);
  EXPECT_NEAR(image.intrinsics.fx, 500.0, 0.5);
  EXPECT_NEAR(image.intrinsics.fy, 510.0, 0.5);
  EXPECT_NEAR(image.intrinsics.cx, 300.0, 0.5);
  EXPECT_NEAR(image.intrinsics.cy, 250.0, 0.5);
  ASSERT_EQ(image.object.size(), 640u * 480u);
  EXPECT_EQ(image.objects, (std::vector<int>{scene.objects[0].id, scene.objects[1].id}));
  // Every object point's pixel carries its object's code.
  for (std::size_t k = 0; k < 2; ++k) {
    long coded = std::count(image.object.begin(), image.object.end(),
                            static_cast<std::uint8_t>(CameraImage::kFirstObject + k));
    EXPECT_EQ(coded, static_cast<long>(scene.objects[k].points.size()));
  }

  CameraImageOptions thumb;
  thumb.step = 4;
  const CameraImage small = cameraImageOf(scene, thumb);
  EXPECT_EQ(small.intrinsics.width, 160);
  EXPECT_EQ(small.intrinsics.height, 120);
  EXPECT_NEAR(small.intrinsics.fx, 125.0, 0.2);
  EXPECT_NEAR(small.intrinsics.cx, 75.0, 0.2);
  thumb.step = 0;
  EXPECT_THROW(cameraImageOf(scene, thumb), InputError);
}

TEST(CameraImageTest, UnorganizedCloudsAreProjectedWithTheDefaultCamera) {
  perception::PointCloudScene scene = renderedScene(synthetic::CameraIntrinsics{});
  // Drop the layout: the points are projected instead of placed.
  scene.cloud.width = static_cast<std::uint32_t>(scene.cloud.points.size());
  scene.cloud.height = 1;
  for (perception::ObjectPoints& o : scene.objects) std::fill(o.pixel.begin(), o.pixel.end(), -1);
  const CameraImage image = cameraImageOf(scene);
  EXPECT_FALSE(image.intrinsics.fitted);
  const long box = std::count(image.object.begin(), image.object.end(), CameraImage::kFirstObject);
  // The default camera is the renderer's: nearly every object point lands on its own pixel.
  EXPECT_GT(box, static_cast<long>(0.95 * scene.objects[0].points.size()));
}

TEST(ReportHtmlTest, EmbeddedTextCannotEndTheScript) {
  const std::string s = scriptJson({{"source", "</script><script>alert(1)</script>"}});
  EXPECT_EQ(s.find("</"), std::string::npos) << s;
  EXPECT_EQ(escapeHtml("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  const std::uint8_t bytes[] = {'M', 'a', 'n', 'y'};
  EXPECT_EQ(base64(bytes, 4), "TWFueQ==");
  EXPECT_EQ(base64(bytes, 3), "TWFu");
}

}  // namespace
}  // namespace cairn::report
