// write_cloud_file OUT [PCD]: the cloud file cyclone_peer publishes (cloud_file.h), of the PCD
// file given, or of the synthetic test scene (the renderer's organized 640 x 480 Kinect cloud of
// tests/dds/process_harness.cpp). Used by scripts/cloud_stream_measure.sh. Exit 2 on bad input.
#include <iostream>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"
#include "cloud_file.h"
#include "dds/process_harness.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: write_cloud_file OUT [PCD]\n";
    return argc == 2 ? 0 : 2;
  }
  try {
    const cairn::PointCloud cloud =
        argc == 3 ? cairn::perception::readPcd(argv[2]) : cairn::dds::testing::testSceneCloud();
    cairn::interop::writeCloudFile(cloud, argv[1]);
    std::cout << argv[1] << ": " << cloud.width << " x " << cloud.height << " points\n";
  } catch (const cairn::InputError& e) {
    std::cerr << "write_cloud_file: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
