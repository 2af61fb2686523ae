// uavision mono: two frames of one moving camera with known poses -> 3-D obstacles with a
// shape class (Lee et al.); uavision match: one detector's matches between two images.
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "sequence_pipeline.hpp"
#include "uav/calibration.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"
#include "uav/mono_output.hpp"
#include "uav/poses.hpp"

namespace uav::cli {

namespace {

struct MonoArgs {
  std::string calib, poses, out;
  std::vector<std::string> frames;
  bool sequential = false;
  int input_bits = 0;
  float sift_ratio = MonoParams{}.sift_ratio, mops_ratio = MonoParams{}.mops_ratio;
  BackendFlags flags;
};

int run_mono(const MonoArgs& a) {
  CameraIntrinsics intr = read_mono_intrinsics(a.calib);
  std::vector<std::string> warnings;
  std::vector<Pose> poses = read_tum_trajectory(a.poses, &warnings);
  for (auto& w : warnings) std::cerr << "uavision: warning: " << w << "\n";
  if (poses.size() < 2)
    throw Error(ErrorCode::Io, a.poses + ": " + std::to_string(poses.size()) +
                                   " pose(s) for 2 frames (line i is the pose of frame i)");
  cv::Mat prev, cur;  // one bit depth for both frames
  read_pair_gray(a.frames[0], a.frames[1], a.input_bits, prev, cur);
  auto rt = a.flags.make_runtime();
  MonoParams p;
  p.concurrent = !a.sequential;
  p.sift_ratio = a.sift_ratio;
  p.mops_ratio = a.mops_ratio;
  MonoObstacleDetector det(*rt, PinholeCamera{intr.K, intr.D}, p);
  ensure_output_dir(a.out);
  MonoResult r = det.detect(prev, cur, to_isometry(poses[0]), to_isometry(poses[1]));
  write_mono_outputs(a.out, r, prev, cur);
  std::cout << "MOPS: " << r.mops.keypoints_prev << "/" << r.mops.keypoints_cur << " keypoints, "
            << r.mops.matches << " matches, " << r.mops.points << " points\n"
            << "SIFT: " << r.sift.keypoints_prev << "/" << r.sift.keypoints_cur << " keypoints, "
            << r.sift.matches << " matches, " << r.sift.points << " points\n";
  for (const auto& o : r.obstacles)
    std::cout << "  #" << o.id << " " << to_string(o.kind) << " at " << o.outline_distance_m
              << " m (" << o.outline_points << " outline, " << o.interior_points
              << " interior points)\n";
  if (!r.note.empty()) std::cout << "no obstacles: " << r.note << "\n";
  std::cout << "total " << r.total_ms << " ms (" << (r.concurrent ? "concurrent" : "sequential")
            << ", " << r.backend << "); wrote " << a.out
            << "/{result.json,points.csv,overlay.png,...}\n";
  return 0;
}

struct MatchArgs {
  std::string detector = "sift", a, b, out;
  float ratio = -1;
  int input_bits = 0;
  BackendFlags flags;
};

int run_match(const MatchArgs& m) {
  cv::Mat a, b;
  read_pair_gray(m.a, m.b, m.input_bits, a, b);
  auto rt = m.flags.make_runtime();
  ensure_output_dir(m.out);
  const bool sift = m.detector == "sift";
  Features fa = sift ? detect_sift(*rt, a) : detect_mops(*rt, a);
  Features fb = sift ? detect_sift(*rt, b) : detect_mops(*rt, b);
  std::vector<KnnMatch> knn;
  match_descriptors(*rt, fa.descriptors, fb.descriptors, knn);
  const float ratio = m.ratio > 0 ? m.ratio : (sift ? 0.6f : 0.7f);
  auto matches = ratio_test(knn, ratio);
  std::ostringstream csv;
  csv << "xa,ya,xb,yb,distance\n";
  std::vector<std::pair<cv::Point2f, cv::Point2f>> lines;
  for (auto& x : matches) {
    const auto& ka = fa.keypoints[x.query];
    const auto& kb = fb.keypoints[x.train];
    csv << ka.x << "," << ka.y << "," << kb.x << "," << kb.y << "," << x.distance << "\n";
    lines.push_back({{ka.x, ka.y}, {kb.x, kb.y}});
  }
  write_file(m.out + "/matches.csv", csv.str());
  write_image(m.out + "/matches.png", matches_picture(a, b, lines));
  std::cout << m.detector << ": " << fa.keypoints.size() << " / " << fb.keypoints.size()
            << " keypoints, " << matches.size() << " matches (ratio " << ratio << "); wrote "
            << m.out << "/{matches.csv,matches.png}\n";
  return 0;
}

}  // namespace

void add_mono(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "mono", "Monocular obstacles from two frames with known poses (MOPS + SIFT)");
  auto a = std::make_shared<MonoArgs>();
  cmd->add_option("--calib", a->calib,
                  "intrinsics: OpenCV YAML (K1 D1), fx fy cx cy, or EuRoC sensor.yaml")
      ->required();
  cmd->add_option("--frames", a->frames, "PREV CUR images")->required()->expected(2);
  cmd->add_option("--poses", a->poses, "TUM trajectory, camera-to-world; line i = frame i")
      ->required();
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--input-bits", a->input_bits,
                  "bit depth of 16-bit frames, 8..16 (default: the PNG's sBIT chunk, else the "
                  "highest set bit of the two frames)")
      ->check(CLI::Range(0, 16));
  cmd->add_flag("--sequential", a->sequential,
                "run the MOPS and SIFT branches one after the other, each with the threads it "
                "has in a concurrent run (half the cores)");
  cmd->add_option("--sift-ratio", a->sift_ratio, "SIFT ratio test (default 0.6)")
      ->check(CLI::Range(0.05, 1.0));
  cmd->add_option("--mops-ratio", a->mops_ratio, "MOPS ratio test (default 0.8)")
      ->check(CLI::Range(0.05, 1.0));
  a->flags.add_to(cmd);
  cmd->callback([&action, a] { action = [a] { return run_mono(*a); }; });

  auto* mc = app.add_subcommand("match", "Detect and match one kind of feature between two images");
  auto m = std::make_shared<MatchArgs>();
  mc->add_option("--detector", m->detector, "mops | sift")->check(CLI::IsMember({"mops", "sift"}));
  mc->add_option("--a", m->a, "image A")->required();
  mc->add_option("--b", m->b, "image B")->required();
  mc->add_option("--out", m->out, "output directory")->required();
  mc->add_option("--ratio", m->ratio, "ratio test (default 0.6 SIFT, 0.7 MOPS)")
      ->check(CLI::Range(0.05, 1.0));
  mc->add_option("--input-bits", m->input_bits,
                 "bit depth of 16-bit images, 8..16 (default: the PNG's sBIT chunk, else the "
                 "highest set bit of the two images)")
      ->check(CLI::Range(0, 16));
  m->flags.add_to(mc);
  mc->callback([&action, m] { action = [m] { return run_match(*m); }; });
}

}  // namespace uav::cli
