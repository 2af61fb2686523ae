// SIFT quality against cv::SIFT on the Oxford affine sets (ground-truth homographies): correct
// matches and precision with Lowe's ratio test 0.6, pairs 1-2 and 1-3.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/test_support.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"
#include "uav/sift.hpp"

namespace uav {
namespace {

constexpr float kRatio = 0.6f;
constexpr double kCorrectPx = 3.0;

struct Score {
  int correct = 0, total = 0;
  double precision() const { return total ? double(correct) / total : 0.0; }
};

// x2 = H x1 (VGG's plain-text 3 x 3).
cv::Matx33d read_homography(const std::string& path) {
  std::ifstream f(path);
  cv::Matx33d h;
  for (int i = 0; i < 9; ++i) f >> h.val[i];
  if (!f) ADD_FAILURE() << "cannot read " << path;
  return h;
}

bool correct(const cv::Matx33d& h, cv::Point2f a, cv::Point2f b) {
  const cv::Vec3d p = h * cv::Vec3d(a.x, a.y, 1);
  return std::hypot(p[0] / p[2] - b.x, p[1] / p[2] - b.y) <= kCorrectPx;
}

Score score_ours(Runtime& rt, const Features& a, const Features& b, const cv::Matx33d& h) {
  std::vector<KnnMatch> knn;
  match_descriptors(rt, a.descriptors, b.descriptors, knn);
  Score s;
  for (const Match& m : ratio_test(knn, kRatio)) {
    ++s.total;
    const Keypoint &ka = a.keypoints[m.query], &kb = b.keypoints[m.train];
    s.correct += correct(h, {ka.x, ka.y}, {kb.x, kb.y});
  }
  return s;
}

struct CvFeatures {
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
};

Score score_opencv(const CvFeatures& a, const CvFeatures& b, const cv::Matx33d& h) {
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(a.desc, b.desc, knn, 2);
  Score s;
  for (const auto& k : knn) {
    if (k.empty() || (k.size() == 2 && !(k[0].distance < kRatio * k[1].distance))) continue;
    ++s.total;
    s.correct += correct(h, a.kp[k[0].queryIdx].pt, b.kp[k[0].trainIdx].pt);
  }
  return s;
}

TEST(SiftQuality, OxfordAffineSetsAgainstOpenCV) {
  UAV_DATA_OR_SKIP(affine, "vgg_affine");
  const std::string root = testkit::data_dir();
  Runtime& rt = testkit::fallback_runtime();
  const cv::Ptr<cv::SIFT> reference = cv::SIFT::create();
  std::printf(
      "| set | pair | ours correct / matches | ours precision | OpenCV correct / matches "
      "| OpenCV precision | correct ratio |\n|---|---|---|---|---|---|---|\n");
  int sets = 0;
  for (const char* set : {"graf", "boat", "bikes", "leuven"}) {
    const std::string dir = root + "/vgg_affine/" + set + "/";
    const cv::Mat img1 = cv::imread(dir + "img1.png", cv::IMREAD_GRAYSCALE);
    if (img1.empty()) {
      std::printf("| %s | - | (missing: %simg1.png) |\n", set, dir.c_str());
      continue;
    }
    ++sets;
    const Features ours1 = detect_sift(rt, img1);
    CvFeatures cv1;
    reference->detectAndCompute(img1, cv::noArray(), cv1.kp, cv1.desc);
    for (int k : {2, 3}) {
      SCOPED_TRACE(std::string(set) + " 1-" + std::to_string(k));
      const cv::Mat imgk =
          cv::imread(dir + "img" + std::to_string(k) + ".png", cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(imgk.empty());
      const cv::Matx33d h = read_homography(dir + "H1to" + std::to_string(k) + "p");
      const Features oursk = detect_sift(rt, imgk);
      CvFeatures cvk;
      reference->detectAndCompute(imgk, cv::noArray(), cvk.kp, cvk.desc);
      const Score o = score_ours(rt, ours1, oursk, h), r = score_opencv(cv1, cvk, h);
      std::printf("| %s | 1-%d | %d / %d | %.3f | %d / %d | %.3f | %.2f |\n", set, k, o.correct,
                  o.total, o.precision(), r.correct, r.total, r.precision(),
                  r.correct ? double(o.correct) / r.correct : 0.0);
      EXPECT_GE(o.correct, 0.9 * r.correct);
      EXPECT_GE(o.precision(), r.precision() - 0.05);
    }
  }
  std::fflush(stdout);
  if (sets == 0) UAV_DATA_SKIP("no Oxford affine set under " << affine);
}

}  // namespace
}  // namespace uav
