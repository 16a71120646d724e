// `cairn plan`, `schedule` and `report` (which plans) refuse a cloud with more objects than the
// planner takes (reasoning::kMaxStabilityObjects) as soon as it is read: exit 2, the file and the
// count named, before any object is fitted (no fitting progress). `report --no-plan` does not
// plan, so the limit is not its to apply (not run here: it fits all 65 objects).
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>

#include <string>

#include "cairn/core/random.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/reasoning/stability_model.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn {
namespace {

constexpr int kObjects = reasoning::kMaxStabilityObjects + 1;

// kObjects small boxes on a table in a 9-column grid, rendered from above the grid.
PointCloud crowdedScene() {
  synthetic::SceneBuilder b;
  for (int i = 0; i < kObjects; ++i) {
    b.addBoxOnTable({0.03, 0.03, 0.04}, -0.24 + 0.06 * (i % 9), -0.21 + 0.06 * (i / 9));
  }
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.0, -0.5, 0.7), Eigen::Vector3d(0.0, 0.0, 0.0));
  Rng rng(3);
  return synthetic::renderScene(b.scene(), X_WC, synthetic::CameraIntrinsics{},
                                synthetic::RenderOptions{}, rng);
}

class ObjectLimitCommandTest : public testing::CliTest {};

TEST_F(ObjectLimitCommandTest, PlanningCommandsRefuseTooManyObjectsBeforeFitting) {
  perception::writePcd(file("crowded.pcd"), crowdedScene(), perception::PcdEncoding::kBinary);
  const std::string count = std::to_string(kObjects) + " objects, more than the " +
                            std::to_string(reasoning::kMaxStabilityObjects);
  for (const std::string command : {"plan", "schedule", "report"}) {
    SCOPED_TRACE(command);
    const std::string extra = command == "report" ? " --output " + path("page.html") : "";
    EXPECT_EQ(run(command + " " + path("crowded.pcd") + extra), 2) << out() << err();
    EXPECT_NE(err().find("crowded.pcd: " + count), std::string::npos) << err();
    EXPECT_EQ(err().find("fitting"), std::string::npos) << "refused after fitting: " << err();
  }
}

}  // namespace
}  // namespace cairn
