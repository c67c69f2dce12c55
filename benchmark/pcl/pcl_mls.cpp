// PCL's MovingLeastSquares smoothing, for benchmark/smoothing.sh:
//   pcl_mls IN.xyz OUT.xyz RADIUS [THREADS=2]
// IN holds "x y z [nx ny nz]" lines; OUT gets "x y z nx ny nz", the points
// projected onto PCL's local polynomial (order 2, its default SIMPLE
// projection, Gaussian weights of parameter RADIUS², PCL's defaults) with
// the normals it computes. Prints the seconds the smoothing took.
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: pcl_mls IN.xyz OUT.xyz RADIUS [THREADS=2]\n";
    return 2;
  }
  const double radius = std::stod(argv[3]);
  const int threads = argc > 4 ? std::stoi(argv[4]) : 2;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::ifstream in(argv[1]);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    pcl::PointXYZ p;
    if (fields >> p.x >> p.y >> p.z) cloud->push_back(p);
  }
  if (cloud->empty()) {
    std::cerr << "pcl_mls: no points in " << argv[1] << "\n";
    return 1;
  }
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(cloud);
  mls.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  mls.setSearchRadius(radius);
  mls.setPolynomialOrder(2);
  mls.setComputeNormals(true);
  mls.setNumberOfThreads(threads);
  pcl::PointCloud<pcl::PointNormal> out;
  const auto start = std::chrono::steady_clock::now();
  mls.process(out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ofstream file(argv[2]);
  char buffer[256];
  for (const pcl::PointNormal& p : out) {
    std::snprintf(buffer, sizeof buffer, "%.9g %.9g %.9g %.7g %.7g %.7g\n", p.x, p.y, p.z, p.normal_x, p.normal_y,
                  p.normal_z);
    file << buffer;
  }
  std::printf("%zu of %zu points in %.3f s\n", out.size(), cloud->size(), seconds);
  return file ? 0 : 1;
}
