// Makes the bundled example scene, examples/scene.pcd (and examples/scene_truth.json, the true
// primitives in the camera frame): the situation of the paper's Fig. 5 — a board whose centre of
// mass overhangs its support, kept in place by a can standing on its supported end — next to a
// stack of two boxes, a lying can and a ball. Every object fits the default 10 cm gripper across
// a pair of faces or its diameter, so the whole table can be cleared. Rendered by the Kinect-like
// renderer with noise and a fixed seed, so the file is reproducible:
//   cairn_make_example OUT.pcd OUT_TRUTH.json
#include <fstream>
#include <iostream>

#include "cairn/core/json.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: cairn_make_example OUT.pcd OUT_TRUTH.json\n";
    return 2;
  }
  using cairn::synthetic::SceneBuilder;
  SceneBuilder b(1.0, 0.7);
  // Fig. 5: base box, overhanging board on it, can on the board's supported end.
  const int base = b.addBoxOnTable({0.09, 0.09, 0.15}, -0.05, 0.05);
  const int board = b.addBoxOn(base, {0.28, 0.08, 0.02}, 0.09, 0.0);
  b.addUprightCylinderOn(board, 0.035, 0.12, -0.10, 0.0);
  // A stack of two boxes.
  const int bottom = b.addBoxOnTable({0.16, 0.08, 0.07}, 0.22, -0.12, 0.3);
  b.addBoxOn(bottom, {0.10, 0.08, 0.06}, 0.0, 0.0, 0.2);
  // A can lying on the table and a ball.
  b.addLyingCylinderOnTable(0.04, 0.16, -0.22, -0.15, 0.4);
  b.addSphereOnTable(0.04, 0.05, -0.18);

  const Eigen::Isometry3d X_WC =
      cairn::synthetic::lookAt(Eigen::Vector3d(0.0, -0.75, 0.55), Eigen::Vector3d(0.0, 0.0, 0.06));
  cairn::synthetic::RenderOptions options;
  options.seed = 5;
  const cairn::PointCloud cloud =
      cairn::synthetic::renderScene(b.scene(), X_WC, cairn::synthetic::CameraIntrinsics{}, options);
  cairn::perception::writePcd(argv[1], cloud, cairn::perception::PcdEncoding::kBinaryCompressed);
  std::ofstream truth(argv[2]);
  truth << toJson(cairn::synthetic::transformScene(b.scene(), X_WC.inverse())).dump(2) << "\n";
  std::cerr << "wrote " << argv[1] << " (" << cloud.points.size() << " points) and " << argv[2]
            << "\n";
  return truth ? 0 : 1;
}
