#include "recognition/baseline_pipeline.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

namespace cogrec::recognition {

BaselineResult RunClassicPclPipeline(const OrganizedCloud& cloud) {
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  Cloud::Ptr points(new Cloud);
  std::vector<int> pixel_of;
  for (int i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    points->push_back(pcl::PointXYZ(cloud.p_C[i].x(), cloud.p_C[i].y(), cloud.p_C[i].z()));
    pixel_of.push_back(i);
  }
  BaselineResult result;
  if (points->size() < 3) return result;

  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(0.01);
  sac.setMaxIterations(100);
  sac.setInputCloud(points);
  pcl::PointIndices::Ptr plane(new pcl::PointIndices);
  pcl::ModelCoefficients coefficients;
  sac.segment(*plane, coefficients);
  if (plane->indices.size() < 3) return result;
  for (int k : plane->indices) result.plane_pixels.push_back(pixel_of[k]);

  Cloud::Ptr plane_points(new Cloud);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  extract.setInputCloud(points);
  extract.setIndices(plane);
  extract.filter(*plane_points);
  Cloud::Ptr hull(new Cloud);
  pcl::ConvexHull<pcl::PointXYZ> convex_hull;
  convex_hull.setInputCloud(plane_points);
  convex_hull.setDimension(2);
  convex_hull.reconstruct(*hull);

  pcl::PointIndices::Ptr above(new pcl::PointIndices);
  pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
  prism.setInputCloud(points);
  prism.setInputPlanarHull(hull);
  prism.setHeightLimits(0.01, 0.4);
  prism.segment(*above);
  if (above->indices.empty()) return result;

  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(points, pcl::IndicesConstPtr(new pcl::Indices(above->indices)));
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> euclidean;
  euclidean.setClusterTolerance(0.02);
  euclidean.setMinClusterSize(100);
  euclidean.setMaxClusterSize(1000000);
  euclidean.setSearchMethod(tree);
  euclidean.setInputCloud(points);
  euclidean.setIndices(above);
  euclidean.extract(clusters);
  for (const pcl::PointIndices& cluster : clusters) {
    std::vector<int>& out = result.clusters.emplace_back();
    for (int k : cluster.indices) out.push_back(pixel_of[k]);
  }
  return result;
}

}  // namespace cogrec::recognition
