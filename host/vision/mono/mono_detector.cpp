// MonoObstacleDetector: two branches (MOPS, SIFT) each detect -> match -> triangulate, run
// concurrently by the scheduler, then merged.
#include "uav/mono_detector.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <functional>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "mono/epipolar_refine.hpp"
#include "mono/silhouettes.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"
#include "util/parallel_tasks.hpp"
#include "util/scheduler.hpp"

namespace uav {

namespace {

using Clock = std::chrono::steady_clock;

// Depths of an interior sweep per task of its threads.
constexpr int kSweepDepthsPerTask = 10;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

cv::Mat grey(const cv::Mat& m, const char* name, int bits) {
  if (m.empty()) throw Error(ErrorCode::InvalidArgument, std::string(name) + " frame is empty");
  if ((m.depth() != CV_8U && m.depth() != CV_16U) ||
      (m.channels() != 1 && m.channels() != 3 && m.channels() != 4))
    throw Error(ErrorCode::InvalidArgument,
                std::string(name) + " frame: unsupported type " + cv::typeToString(m.type()));
  return to_gray8(m, bits, std::string(name) + " frame");
}

cv::Matx33d rotation(const Eigen::Isometry3d& T) {
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T.linear()(r, c);
  return R;
}

cv::Vec3d translation(const Eigen::Isometry3d& T) {
  return {T.translation().x(), T.translation().y(), T.translation().z()};
}

// Pixels of the undistorted camera Ku back to the distorted image of cam (cv::projectPoints of
// their rays).
void distort(const cv::Matx33d& Ku, const PinholeCamera& cam, std::vector<cv::Point2f>& px) {
  if (px.empty()) return;
  std::vector<cv::Point3d> rays;
  for (const auto& p : px)
    rays.emplace_back((p.x - Ku(0, 2)) / Ku(0, 0), (p.y - Ku(1, 2)) / Ku(1, 1), 1.0);
  std::vector<cv::Point2d> out;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K), cam.D, out);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = cv::Point2f(out[i]);
}

// Every pixel of a result found on undistorted frames, into the input frames.
void distort_pixels(const cv::Matx33d& Ku, const PinholeCamera& cam, MonoResult& r) {
  std::vector<cv::Point2f> px;
  for (const auto& p : r.points) px.push_back(p.pixel);
  distort(Ku, cam, px);
  for (std::size_t i = 0; i < px.size(); ++i) r.points[i].pixel = px[i];
  for (auto* matches : {&r.mops_matches, &r.sift_matches}) {
    std::vector<cv::Point2f> a, b;
    for (const auto& m : *matches) {
      a.push_back(m.first);
      b.push_back(m.second);
    }
    distort(Ku, cam, a);
    distort(Ku, cam, b);
    for (std::size_t i = 0; i < a.size(); ++i) (*matches)[i] = {a[i], b[i]};
  }
  for (auto& o : r.obstacles) {
    distort(Ku, cam, o.outline);
    o.bbox_px = cv::boundingRect(o.outline);
  }
}

// A MOPS point the triangulation rejected only for its parallax or its depth uncertainty (near
// the epipole), whose depth is still good enough to tell an obstacle from the wall behind it.
bool coarse_point(const TriangulatedPoint& t, const MonoParams& p) {
  if (t.status != TriangulationStatus::LowParallax && t.status != TriangulationStatus::Uncertain)
    return false;
  return t.reprojection_px <= p.triangulation.max_reprojection_px &&
         t.point.z >= p.triangulation.min_depth_m && t.point.z <= p.triangulation.max_depth_m &&
         t.depth_uncertainty <= p.coarse_max_depth_uncertainty;
}

// The forward matches whose CUR row's own nearest PREV row (in CUR's band of F_back = F^T) is
// their PREV row. The backward search runs only for the CUR rows that some forward match
// uses: each row's 2-NN does not depend on the other query rows, so this is mutual_check
// against the full backward search, at a fraction of its work.
std::vector<Match> mutual_matches(Runtime& rt, const std::vector<Match>& fwd, const cv::Mat& cur,
                                  const cv::Mat& prev, const cv::Matx33f& F_back,
                                  const EpipolarFilter& epi) {
  std::vector<int> rows;
  std::vector<char> used(std::size_t(cur.rows), 0);
  for (const Match& m : fwd)
    if (!used[std::size_t(m.train)]) {
      used[std::size_t(m.train)] = 1;
      rows.push_back(m.train);
    }
  EpipolarFilter back;
  back.F = F_back;
  back.max_distance_px = epi.max_distance_px;
  back.train_points = epi.query_points;
  cv::Mat query(int(rows.size()), cur.cols, cur.type());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    cur.row(rows[i]).copyTo(query.row(int(i)));
    back.query_points.push_back(epi.train_points[std::size_t(rows[i])]);
  }
  std::vector<KnnMatch> some, bwd(std::size_t(cur.rows));
  if (!rows.empty()) {
    MatchParams bp;
    bp.epipolar = &back;
    match_descriptors(rt, query, prev, some, bp);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    bwd[std::size_t(rows[i])] = some[i];
    bwd[std::size_t(rows[i])].query = rows[i];
  }
  return mutual_check(fwd, bwd);
}

// Counts the tasks that have ended: wait(n) blocks until n of them have.
class EndedTasks {
 public:
  void end() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++ended_;
    }
    changed_.notify_all();
  }
  void wait(int n) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return ended_ >= n; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int ended_ = 0;
};

// Ends a task of `tasks` when it goes out of scope (also when the task throws).
struct EndOf {
  EndedTasks& tasks;
  ~EndOf() { tasks.end(); }
};

struct Branch {
  Features prev, cur;
  std::vector<Match> matches;
  std::vector<std::pair<cv::Point2f, cv::Point2f>> pairs;  ///< refined positions, prev, cur
  std::vector<MonoPoint> points;
  std::vector<MonoPoint> coarse;  ///< MOPS points too near the epipole for `points`
  BranchStats stats;
};

}  // namespace

MonoObstacleDetector::MonoObstacleDetector(Runtime& rt, PinholeCamera camera, MonoParams params)
    : rt_(rt), camera_(std::move(camera)), params_(std::move(params)) {
  if (!(camera_.K(0, 0) > 0) || !(camera_.K(1, 1) > 0))
    throw Error(ErrorCode::InvalidArgument, "camera: focal length must be positive");
  check_input_bits(params_.input_bits);
  if (params_.refine_radius < 1 || params_.refine_radius > 31)
    throw Error(ErrorCode::InvalidArgument,
                "refine_radius = " + std::to_string(params_.refine_radius) + " is outside 1..31");
}

MonoResult MonoObstacleDetector::detect(const cv::Mat& prev_in, const cv::Mat& cur_in,
                                        const Eigen::Isometry3d& pose_prev,
                                        const Eigen::Isometry3d& pose_cur) {
  const auto t0 = Clock::now();
  // One bit depth for both frames, so that they scale alike.
  const int bits = input_bit_depth(params_.input_bits, prev_in, cur_in);
  cv::Mat prev = grey(prev_in, "PREV", bits), cur = grey(cur_in, "CUR", bits);
  if (prev.size() != cur.size())
    throw Error(ErrorCode::InvalidArgument, "PREV and CUR frames differ in size");
  // With distortion everything below works on undistorted frames whose camera, K_u, keeps
  // only pixels the input sees (alpha 0: no border without image).
  const bool distorted = !camera_.D.empty() && cv::countNonZero(camera_.D) > 0;
  if (distorted && undistort_x_.size() != cur.size()) {
    undistorted_K_ = cv::getOptimalNewCameraMatrix(camera_.K, camera_.D, cur.size(), 0.0);
    cv::initUndistortRectifyMap(camera_.K, camera_.D, cv::noArray(), undistorted_K_, cur.size(),
                                CV_32FC1, undistort_x_, undistort_y_);
  }
  const PinholeCamera cam{distorted ? undistorted_K_ : camera_.K, cv::Mat()};
  if (distorted) {
    cv::Mat up, uc;  // new images: prev and cur may share the caller's pixels
    cv::remap(prev, up, undistort_x_, undistort_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(cur, uc, undistort_x_, undistort_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    prev = up;
    cur = uc;
  }
  if (!pose_prev.matrix().allFinite() || !pose_cur.matrix().allFinite())
    throw Error(ErrorCode::InvalidArgument, "poses must be finite");
  if ((pose_prev.translation() - pose_cur.translation()).norm() < 1e-6)
    throw Error(ErrorCode::InvalidArgument,
                "PREV and CUR poses have the same camera centre: no baseline, so no depth");

  MonoResult r;
  r.backend = rt_.describe();
  r.concurrent = params_.concurrent;
  const cv::Matx33f F = fundamental_from_poses(cam.K, rotation(pose_prev), translation(pose_prev),
                                               rotation(pose_cur), translation(pose_cur));
  cv::Mat &prev_f = prev_f_, &cur_f = cur_f_;
  if (params_.refine) {
    prev.convertTo(prev_f, CV_32F);
    cur.convertTo(cur_f, CV_32F);
  }
  mono::EpipolarRefineParams rp;
  rp.radius = params_.refine_radius;
  rp.search_px = params_.refine_search_px;
  rp.min_zncc = params_.refine_min_zncc;
  auto run = [&](Branch& b, bool mops, float ratio) {
    const auto tb = Clock::now();
    if (mops) {
      b.prev = detect_mops(rt_, prev, params_.mops);
      b.cur = detect_mops(rt_, cur, params_.mops);
    } else {
      b.prev = detect_sift(rt_, prev, params_.sift);
      b.cur = detect_sift(rt_, cur, params_.sift);
    }
    b.stats.keypoints_prev = int(b.prev.keypoints.size());
    b.stats.keypoints_cur = int(b.cur.keypoints.size());
    if (b.prev.keypoints.empty() || b.cur.keypoints.empty()) {
      b.stats.ms = ms_since(tb);
      return;
    }
    // Candidates restricted to the epipolar band of the known motion (prev -> cur).
    EpipolarFilter epi;
    epi.F = F;
    epi.max_distance_px = float(params_.epipolar_px);
    for (auto& k : b.prev.keypoints) epi.query_points.emplace_back(k.x, k.y);
    for (auto& k : b.cur.keypoints) epi.train_points.emplace_back(k.x, k.y);
    MatchParams mp;
    mp.epipolar = &epi;
    std::vector<KnnMatch> fwd;
    match_descriptors(rt_, b.prev.descriptors, b.cur.descriptors, fwd, mp);
    b.matches = ratio_test(fwd, ratio);
    if (params_.mutual)
      b.matches = mutual_matches(rt_, b.matches, b.cur.descriptors, b.prev.descriptors, F.t(), epi);
    std::vector<cv::Point2f> pa, pb;
    for (auto& m : b.matches) {
      pa.push_back(epi.query_points[m.query]);
      pb.push_back(epi.train_points[m.train]);
    }
    if (params_.refine) {
      // Local scale CUR / PREV from a first triangulation of the unrefined matches.
      const auto rough =
          triangulate_points(cam, pose_prev, pose_cur, pa, pb, params_.triangulation);
      const Eigen::Isometry3d cur_to_prev = pose_prev.inverse() * pose_cur;
      std::vector<float> scale(pa.size(), 1.0f);
      for (std::size_t i = 0; i < pa.size(); ++i) {
        const cv::Point3d& X = rough[i].point;
        const double z_prev = (cur_to_prev * Eigen::Vector3d(X.x, X.y, X.z)).z();
        if (X.z > 0 && z_prev > 0) scale[i] = float(std::clamp(z_prev / X.z, 0.5, 2.0));
      }
      const std::vector<bool> keep =
          mono::refine_along_epipolar(prev_f, cur_f, F, pa, pb, scale, rp);
      std::size_t n = 0;
      for (std::size_t i = 0; i < keep.size(); ++i)
        if (keep[i]) {
          b.matches[n] = b.matches[i];
          pa[n] = pa[i];
          pb[n] = pb[i];
          ++n;
        }
      b.matches.resize(n);
      pa.resize(n);
      pb.resize(n);
    }
    b.stats.matches = int(b.matches.size());
    for (std::size_t i = 0; i < pa.size(); ++i) b.pairs.emplace_back(pa[i], pb[i]);
    auto tri = triangulate_points(cam, pose_prev, pose_cur, pa, pb, params_.triangulation);
    for (std::size_t i = 0; i < tri.size(); ++i)
      if (tri[i].status == TriangulationStatus::Ok)
        b.points.push_back({pb[i], tri[i].point, mops, tri[i].depth_uncertainty});
      else if (mops && coarse_point(tri[i], params_))
        b.coarse.push_back({pb[i], tri[i].point, mops, tri[i].depth_uncertainty});
    b.stats.points = int(b.points.size());
    b.stats.ms = ms_since(tb);
  };
  Branch mops, sift;
  std::vector<SilhouetteFace> faces, thin_faces;
  // The silhouettes need only the images and the poses: four tasks, the longest first, claimed
  // by two runners (the faces of the main flat mask count to the SIFT branch's CPU time, those
  // of the thin mask to MOPS's).
  const bool thin = params_.silhouettes && params_.thin_flat_radius > 0 &&
                    params_.thin_flat_radius != params_.flat_radius;
  double mops_cpu = 0, thin_cpu = 0, sift_cpu = 0, faces_cpu = 0;
  auto timed = [](double& cpu, auto&& f) {
    const double c0 = thread_cpu_ms();
    f();
    cpu = thread_cpu_ms() - c0;
  };
  EndedTasks branches;
  std::vector<std::function<void()>> tasks = {
      [&] {
        EndOf end{branches};
        timed(mops_cpu, [&] { run(mops, true, params_.mops_ratio); });
      },
      [&] {
        EndOf end{branches};
        timed(sift_cpu, [&] { run(sift, false, params_.sift_ratio); });
      }};
  // The flat masks of both radii share each frame's gradient image: the first face task to
  // need one computes it, the other waits for it; they take the frames in opposite orders, so
  // that when both start together each computes one.
  cv::Mat* gradient = gradient_;
  std::once_flag gradient_once[2];
  auto gradient_of = [&](int i) -> const cv::Mat& {
    std::call_once(gradient_once[i],
                   [&] { mono::flat_gradient(i == 0 ? prev : cur, gradient[i]); });
    return gradient[i];
  };
  // Each face task's scratch images share the buffers this detector keeps for it.
  auto faces_of = [&](int radius, bool prev_first, cv::Mat* kept) {
    const cv::Mat& a = gradient_of(prev_first ? 0 : 1);
    const cv::Mat& b = gradient_of(prev_first ? 1 : 0);
    mono::FlatScratch s{kept[0], kept[1], kept[2], kept[3]};
    auto out = mono::flat_faces_of_gradients(prev_first ? a : b, prev_first ? b : a, cam, pose_prev,
                                             pose_cur, radius, params_, s);
    kept[0] = s.mean;
    kept[1] = s.prev_mask;
    kept[2] = s.cur_mask;
    kept[3] = s.labels;
    return out;
  };
  if (params_.silhouettes)
    tasks.push_back([&] {
      timed(faces_cpu, [&] { faces = faces_of(params_.flat_radius, true, flat_scratch_[0]); });
    });
  if (thin)
    tasks.push_back([&] {
      timed(thin_cpu,
            [&] { thin_faces = faces_of(params_.thin_flat_radius, false, flat_scratch_[1]); });
    });
  // The points' outlines need only the two branches: the last task, which the runner that
  // claims it starts once both branches have ended (while the other runner may still find
  // silhouettes). The faces join them after all tasks.
  PointOutlines outlines;
  double points_merge_ms = 0;
  tasks.push_back([&] {
    branches.wait(2);
    const auto t = Clock::now();
    outlines = merge_points(mops.points, sift.points, params_, cur.size(), mops.coarse);
    points_merge_ms = ms_since(t);
  });
  run_tasks(tasks, params_.concurrent);
  mops.stats.cpu_ms = mops_cpu + thin_cpu;
  sift.stats.cpu_ms = sift_cpu + faces_cpu;
  faces.insert(faces.end(), thin_faces.begin(), thin_faces.end());
  r.mops = mops.stats;
  r.sift = sift.stats;
  r.mops_matches = mops.pairs;
  r.sift_matches = sift.pairs;

  const auto tm = Clock::now();
  r.points = mops.points;
  r.points.insert(r.points.end(), sift.points.begin(), sift.points.end());
  const cv::Vec4d ground = outlines.ground;
  r.obstacles = merge_faces(std::move(outlines), sift.points, faces, params_);
  // The sweep's region is the hull shrunk further (to 0.6): a frame's bars, seen at an angle
  // with their side faces, reach into the 0.7 hull and pull the correlation to the frame's
  // own depth.
  MonoParams sweep_params = params_;
  sweep_params.interior_shrink = std::min(params_.interior_shrink, 0.6);
  // The sweeps of different obstacles are independent: one task each, on all the threads.
  // An obstacle with wall points beside it (not seen through it) is not swept. One with fewer
  // than interior_few_points interior points, not `open`, is swept too, and takes the sweep's
  // DS only where it says `open` (MonoParams::interior_few_points).
  std::vector<MonoObstacle*> swept;
  for (MonoObstacle& o : r.obstacles)
    if (o.beside_points == 0 &&
        (o.interior_points < params_.interior_min_points ||
         (o.interior_points < params_.interior_few_points && o.kind != ObstacleKind::Open)))
      swept.push_back(&o);
  // Each sweep's depths are independent too: tasks of kSweepDepthsPerTask depths, after the
  // samples of each region (the same scores, so the same depths, as interior_depth).
  std::vector<std::optional<mono::InteriorSweep>> samples(swept.size());
  util::parallel_tasks(int(swept.size()), [&](int i) {
    samples[i] = mono::interior_samples(cur, cam, pose_prev, pose_cur,
                                        interior_region(*swept[i], sweep_params),
                                        swept[i]->outline_distance_m, params_, ground);
  });
  const int steps = mono::interior_steps();
  const int chunks = (steps + kSweepDepthsPerTask - 1) / kSweepDepthsPerTask;
  std::vector<std::vector<double>> scores(swept.size(), std::vector<double>(steps));
  util::parallel_tasks(int(swept.size()) * chunks, [&](int t) {
    const std::size_t i = std::size_t(t / chunks);
    if (!samples[i]) return;
    std::vector<float> qx, qy;
    const int k0 = (t % chunks) * kSweepDepthsPerTask;
    for (int k = k0; k < std::min(steps, k0 + kSweepDepthsPerTask); ++k)
      scores[i][std::size_t(k)] = mono::interior_score(*samples[i], prev, k, qx, qy);
  });
  std::vector<std::optional<mono::InteriorDepth>> sweeps(swept.size());
  for (std::size_t i = 0; i < swept.size(); ++i)
    if (samples[i])
      sweeps[i] = mono::interior_pick(scores[i], swept[i]->outline_distance_m, params_);
  for (std::size_t i = 0; i < swept.size(); ++i) {
    if (!sweeps[i]) continue;
    MonoObstacle& o = *swept[i];
    if (o.interior_points >= params_.interior_min_points &&
        kind_from_distances(o.outline_distance_m, sweeps[i]->depth_m, params_) !=
            ObstacleKind::Open)
      continue;
    o.interior_distance_m = sweeps[i]->depth_m;
    o.interior_from_sweep = true;
    o.kind = kind_from_distances(o.outline_distance_m, sweeps[i]->depth_m, params_);
  }
  r.merge_ms = points_merge_ms + ms_since(tm);
  if (r.obstacles.empty()) {
    if (mops.stats.keypoints_cur == 0 && sift.stats.keypoints_cur == 0)
      r.note = "no features: the frames are blank or without texture";
    else if (mops.stats.points + sift.stats.points == 0)
      r.note = "too few matches survived the ratio, epipolar and triangulation checks";
    else
      r.note = "no cluster of outline points large enough for an obstacle";
  }
  if (distorted) distort_pixels(cam.K, camera_, r);
  r.total_ms = ms_since(t0);
  return r;
}

}  // namespace uav
