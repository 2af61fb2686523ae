// uav_eval_scenes: obstacle recall and precision on rendered scene sets (textured,
// low-texture and the variations of unseen scenes; 320x240 and 640x480; narrow and wide
// baselines), for the matchers through the pipeline, the ground-truth disparity through the
// pipeline and the depth oracle, all scored with one box per obstacle (IoU >= 0.3); printed
// as Markdown tables, with the extraction's losses (ground truth against the oracle) counted
// by cause and, with --diagnose N, listed.
// Usage: uav_eval_scenes [--scenes N] [--seed S] [--sets a,b,..] [--sizes 320,640]
//                        [--baselines 0.06,0.2] [--diagnose N]
//                        [--diagnose-sgm 1] [--sgm-fill 0] [--fill-agree PX] [--sgm k=v,..]
//                        [--mixed R] [--planes 0|1] [--edge-k K] [--sad 0]
//                        [--edge-mix K] [--edge-mix-invalid 0|1] [--edge-mix-outside 0|1]
//                        [--edge-mix-far 0|1] [--edge-snap R] [--dump DIR]
// --edge-mix K: the sad row becomes sgm's disparity with the pixels within K px of a true
// depth discontinuity taken from the rendered disparity (or made invalid), fed to the
// pipeline as given disparity (K = 0: sgm's own disparity unchanged, fed the same way);
// --edge-mix-outside 1: the rendered disparity everywhere except within K px of the edges;
// --edge-mix-far 1: those pixels take sgm's smallest disparity within 2K+1 px along the row.
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "depth_oracle.hpp"
#include "edge_mix.hpp"
#include "merge_gaps.hpp"
#include "scene_diagnosis.hpp"
#include "scene_sets.hpp"
#include "sgm_keys.hpp"
#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/image_io.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_output.hpp"
#include "uav/synth.hpp"

namespace {

using namespace uav;

struct Options {
  int scenes = 20;
  unsigned seed = 900;
  std::vector<std::string> sets;
  std::vector<int> sizes{320, 640};
  std::vector<double> baselines{0.06, 0.20};
  int diagnose = 0;
  bool diagnose_sgm = false;  ///< --diagnose-sgm 1: notes name the sgm row's false boxes
  std::string dump;      ///< --dump DIR: each scene's sgm result files (overlay, disparity, ...)
  bool sgm_fill = true;  ///< --sgm-fill 0: the sgm row without the segment fill
  float fill_agree = MatcherParams{}.segment_fill_agree_px;  ///< --fill-agree PX
  SgmParams sgm = MatcherParams{}.sgm;  ///< --sgm k=v,k=v: the sgm row's (sgm_keys.hpp)
  bool sad = true;                      ///< --sad 0: leave the sad row out (empty in the table)
  double mixed = StereoParams{}.bands.mixed_pixel_ratio;     ///< --mixed R: the sgm row's ratio
  bool planes = StereoParams{}.bands.refit_planes;           ///< --planes 0|1: the sgm row's refit
  double edge_k = StereoParams{}.bands.edge_noise_multiple;  ///< --edge-k K: the sgm row's
  int edge_mix = -1;              ///< --edge-mix K: the sad row is sgm mixed at true edges
  bool edge_mix_invalid = false;  ///< --edge-mix-invalid 1: those pixels invalid instead
  bool edge_mix_outside = false;  ///< --edge-mix-outside 1: GT outside the band, sgm in it
  bool edge_mix_far = false;      ///< --edge-mix-far 1: the band takes sgm's farther side
  double edge_snap = MatcherParams{}.sgm_edge_snap_ratio;  ///< --edge-snap R: the sgm row's
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "uav_eval_scenes: %s\nusage: uav_eval_scenes [--scenes N] [--seed S] "
               "[--sets a,b,..] [--sizes 320,640] [--baselines 0.06,0.2] [--diagnose N]\n"
               "sets:",
               why);
  for (const auto& k : bench::scene_kinds()) std::fprintf(stderr, " %s", k.name.c_str());
  std::fprintf(stderr, "\n");
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (const auto& k : bench::scene_kinds()) o.sets.push_back(k.name);
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + flag).c_str());
    const std::string value = argv[++i];
    if (flag == "--scenes") {
      o.scenes = std::atoi(value.c_str());
    } else if (flag == "--seed") {
      o.seed = unsigned(std::strtoul(value.c_str(), nullptr, 10));
    } else if (flag == "--sets") {
      o.sets = split(value);
    } else if (flag == "--sizes") {
      o.sizes.clear();
      for (const auto& s : split(value)) o.sizes.push_back(std::atoi(s.c_str()));
    } else if (flag == "--baselines") {
      o.baselines.clear();
      for (const auto& s : split(value)) o.baselines.push_back(std::atof(s.c_str()));
    } else if (flag == "--diagnose-sgm") {
      o.diagnose_sgm = std::atoi(value.c_str()) != 0;
    } else if (flag == "--sgm-fill") {
      o.sgm_fill = std::atoi(value.c_str()) != 0;
    } else if (flag == "--sgm") {
      for (const auto& word : split(value))
        if (!bench::apply_sgm_word(o.sgm, word)) usage(("--sgm: unknown " + word).c_str());
    } else if (flag == "--fill-agree") {
      o.fill_agree = float(std::atof(value.c_str()));
    } else if (flag == "--planes") {
      o.planes = std::atoi(value.c_str()) != 0;
    } else if (flag == "--edge-k") {
      o.edge_k = std::atof(value.c_str());
    } else if (flag == "--mixed") {
      o.mixed = std::atof(value.c_str());
    } else if (flag == "--sad") {
      o.sad = std::atoi(value.c_str()) != 0;
    } else if (flag == "--edge-mix") {
      o.edge_mix = std::atoi(value.c_str());
    } else if (flag == "--edge-mix-invalid") {
      o.edge_mix_invalid = std::atoi(value.c_str()) != 0;
    } else if (flag == "--edge-mix-outside") {
      o.edge_mix_outside = std::atoi(value.c_str()) != 0;
    } else if (flag == "--edge-mix-far") {
      o.edge_mix_far = std::atoi(value.c_str()) != 0;
    } else if (flag == "--edge-snap") {
      o.edge_snap = std::atof(value.c_str());
    } else if (flag == "--dump") {
      o.dump = value;
    } else if (flag == "--diagnose") {
      o.diagnose = std::atoi(value.c_str());
    } else {
      usage(("unknown flag " + flag).c_str());
    }
  }
  if (o.scenes < 1) usage("--scenes must be >= 1");
  if (o.edge_mix >= 0) o.sad = true;
  for (int s : o.sizes)
    if (s < 64 || s % 4) usage("--sizes: widths >= 64, multiples of 4");
  for (double b : o.baselines)
    if (!(b > 0.005 && b < 2)) usage("--baselines: metres in (0.005, 2)");
  for (const auto& name : o.sets) {
    bool known = false;
    for (const auto& k : bench::scene_kinds()) known |= k.name == name;
    if (!known) usage(("unknown set " + name).c_str());
  }
  return o;
}

// The rows of each set: the two matchers, the rendered disparity, the depth oracle.
enum Row { kSgm, kSad, kTruth, kOracle, kRows };
constexpr const char* kRowNames[kRows] = {"sgm", "sad", "GT disparity", "oracle"};

struct SetResult {
  std::string kind;
  int width = 0;
  double baseline = 0;
  int num_disparities = 0;
  std::array<testkit::BandScore, kRows> rows;
  std::array<int, bench::kLossCauses> causes{};  ///< GT-disparity losses the oracle found
  int false_boxes = 0;                           ///< GT-disparity boxes matching nothing
  int oracle_misses = 0;           ///< obstacles GT disparity finds and the oracle misses
  std::vector<std::string> notes;  ///< diagnosed examples
  double seconds = 0;
};

StereoParams params_for(StereoMatcher m) {
  StereoParams p;
  p.matcher.kind = m;
  return p;
}

void note(SetResult& out, const Options& opt, unsigned seed, const BandResult& band,
          const std::string& text) {
  if (int(out.notes.size()) >= opt.diagnose) return;
  char head[96];
  std::snprintf(head, sizeof head, "seed %u, band %.1f m: ", seed, band.max_distance_m);
  out.notes.push_back(head + text);
}

SetResult run_set(const bench::SceneKind& kind, int width, double baseline, const Options& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  SetResult out;
  out.kind = kind.name;
  out.width = width;
  out.baseline = baseline;
  const synth::SynthCamera rig = bench::scene_rig(width, baseline);
  const StereoCalibration calib = synth::rectified_calibration(rig);
  Runtime& rt = testkit::fallback_runtime();
  StereoParams sgm_params = params_for(StereoMatcher::Sgm);
  sgm_params.matcher.segment_fill = opt.sgm_fill;
  sgm_params.matcher.segment_fill_agree_px = opt.fill_agree;
  sgm_params.matcher.sgm = opt.sgm;
  sgm_params.matcher.sgm_edge_snap_ratio = opt.edge_snap;
  sgm_params.bands.mixed_pixel_ratio = opt.mixed;
  sgm_params.bands.refit_planes = opt.planes;
  sgm_params.bands.edge_noise_multiple = opt.edge_k;
  StereoObstacleDetector sgm(rt, calib, sgm_params);
  StereoObstacleDetector sad(rt, calib, params_for(StereoMatcher::Sad));
  out.num_disparities = sgm.disparity_range().num_disparities;
  const double min_m2 = sgm.params().bands.min_obstacle_area_m2;
  for (int i = 0; i < opt.scenes; ++i) {
    const unsigned seed = opt.seed + unsigned(i);
    const synth::SynthScene scene = synth::random_scene(seed, kind.options);
    const synth::SynthStereo st =
        synth::render_stereo(scene, rig, bench::scene_render_options(seed));
    const cv::Mat truth16 = testkit::truth_disparity16(st.disparity);
    StereoResult matched = sgm.detect(st.left.image, st.right.image);
    StereoResult second;
    if (opt.edge_mix == 0)
      second = sgm.detect_from_disparity(matched.disparity16, st.left.image);
    else if (opt.edge_mix > 0 && opt.edge_mix_far)
      second = sgm.detect_from_disparity(
          bench::farther_at_band(matched.disparity16,
                                 bench::discontinuity_band(st.disparity, opt.edge_mix),
                                 2 * opt.edge_mix + 1),
          st.left.image);
    else if (opt.edge_mix > 0)
      second = sgm.detect_from_disparity(
          bench::mix_at_band(matched.disparity16, truth16,
                             opt.edge_mix_outside
                                 ? 255 - bench::discontinuity_band(st.disparity, opt.edge_mix)
                                 : bench::discontinuity_band(st.disparity, opt.edge_mix),
                             opt.edge_mix_invalid),
          st.left.image);
    else if (opt.sad)
      second = sad.detect(st.left.image, st.right.image);
    const std::array<StereoResult, 3> results = {std::move(matched), std::move(second),
                                                 sgm.detect_from_disparity(truth16, st.left.image)};
    const StereoResult& gt = results[kTruth];
    if (!opt.dump.empty()) {
      const std::string d = opt.dump + "/" + kind.name + "_" + std::to_string(width) + "_" +
                            std::to_string(int(std::lround(100 * baseline))) + "_" +
                            std::to_string(seed);
      std::filesystem::create_directories(d);
      write_stereo_outputs(d, results[0], sgm.params());
      std::filesystem::create_directories(d + "/gt");  // the rendered disparity's result
      write_stereo_outputs(d + "/gt", gt, sgm.params());
      write_image(d + "/left.png", st.left.image);
    }
    for (std::size_t b = 0; b < gt.bands.size(); ++b) {
      const double band_m = gt.bands[b].max_distance_m, min_area = gt.bands[b].min_area_px;
      const auto truth = testkit::band_truth(st.left, band_m, min_area);
      for (int row = 0; row < kTruth + 1; ++row)
        if (row != kSad || opt.sad)
          out.rows[std::size_t(row)].add(
              testkit::score_band(results[std::size_t(row)].bands[b], truth));
      const BandResult oracle = bench::depth_oracle_band(st.left, band_m, min_area);
      out.rows[kOracle].add(testkit::score_band(oracle, truth));
      const std::vector<int> by_gt = testkit::match_band(gt.bands[b], truth);
      const std::vector<int> by_oracle = testkit::match_band(oracle, truth);
      for (std::size_t t = 0; t < truth.size(); ++t) {
        if (by_gt[t] >= 0 || by_oracle[t] < 0) continue;
        const bench::Loss loss = bench::diagnose_loss(scene, st.left, gt, b, truth, t, min_m2);
        ++out.causes[std::size_t(loss.cause)];
        note(out, opt, seed, gt.bands[b], loss.text);
      }
      for (std::size_t t = 0; t < truth.size(); ++t) {
        if (by_oracle[t] >= 0 || by_gt[t] < 0) continue;
        StereoResult as_result;  // the oracle band as a result without a ground mask
        as_result.bands.resize(b + 1);
        as_result.bands[b] = oracle;
        ++out.oracle_misses;
        note(out, opt, seed, oracle,
             "oracle misses (GT disparity finds) " +
                 bench::diagnose_loss(scene, st.left, as_result, b, truth, t, min_m2).text);
      }
      if (opt.diagnose_sgm) {
        const std::vector<int> by_sgm = testkit::match_band(results[0].bands[b], truth);
        std::vector<bool> hit(results[0].bands[b].obstacles.size(), false);
        for (int d : by_sgm)
          if (d >= 0) hit[std::size_t(d)] = true;
        for (std::size_t t = 0; t < truth.size(); ++t) {
          if (by_sgm[t] >= 0 || by_gt[t] < 0) continue;
          const bench::Loss loss =
              bench::diagnose_loss(scene, st.left, results[0], b, truth, t, min_m2);
          std::string gap;
          if (loss.cause == bench::LossCause::Merged || loss.cause == bench::LossCause::Touching)
            gap = "; " + bench::merge_gap(st.left, st.disparity, results[0], b,
                                          std::size_t(loss.detection), truth, loss.merged)
                             .text;
          note(out, opt, seed, results[0].bands[b],
               "sgm misses (GT disparity finds) " + loss.text + gap);
        }
        for (std::size_t d = 0; d < hit.size(); ++d)
          if (!hit[d])
            note(out, opt, seed, results[0].bands[b],
                 "sgm false " + bench::describe_false_box(st.left, results[0].bands[b], d));
      }
      std::vector<bool> used(gt.bands[b].obstacles.size(), false);
      for (int d : by_gt)
        if (d >= 0) used[std::size_t(d)] = true;
      for (std::size_t d = 0; d < used.size(); ++d) {
        if (used[d]) continue;
        ++out.false_boxes;
        note(out, opt, seed, gt.bands[b],
             "false " + bench::describe_false_box(st.left, gt.bands[b], d));
      }
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string recall_precision(const testkit::BandScore& s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f / %.2f", s.recall(), s.precision());
  return buf;
}

std::string of_oracle(const testkit::BandScore& s, const testkit::BandScore& oracle) {
  char buf[16];
  if (oracle.recall() > 0)
    std::snprintf(buf, sizeof buf, "%.2f", s.recall() / oracle.recall());
  else
    std::snprintf(buf, sizeof buf, "-");
  return buf;
}

void print_row(const char* set, const std::string& rig, const SetResult& r) {
  std::printf("| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s |\n", set, rig.c_str(),
              r.rows[kOracle].truths, recall_precision(r.rows[kSgm]).c_str(),
              recall_precision(r.rows[kSad]).c_str(), recall_precision(r.rows[kTruth]).c_str(),
              recall_precision(r.rows[kOracle]).c_str(),
              of_oracle(r.rows[kSgm], r.rows[kOracle]).c_str(),
              of_oracle(r.rows[kSad], r.rows[kOracle]).c_str(),
              of_oracle(r.rows[kTruth], r.rows[kOracle]).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::vector<SetResult> results;
  for (const auto& kind : bench::scene_kinds()) {
    bool wanted = false;
    for (const auto& s : opt.sets) wanted |= s == kind.name;
    if (!wanted) continue;
    for (int width : opt.sizes)
      for (double baseline : opt.baselines) {
        results.push_back(run_set(kind, width, baseline, opt));
        std::fprintf(stderr, "%s %d B %.2f: %.1f s\n", kind.name.c_str(), width, baseline,
                     results.back().seconds);
      }
  }
  std::string second = kRowNames[kSad];
  if (opt.edge_mix >= 0)
    second = "sgm, " + std::to_string(opt.edge_mix) + " px of true edges " +
             (opt.edge_mix_far       ? "take sgm's farther side"
              : opt.edge_mix_outside ? "only, GT elsewhere"
              : opt.edge_mix_invalid ? "invalid"
                                     : "from GT");
  std::printf(
      "\nRecall / precision over both bands (2.0 m, 4.5 m), one box per obstacle (IoU >= 0.3); "
      "%d scenes per set, seeds %u..%u; default StereoParams (disparity range from the rig, "
      "--min-range 0.5 m).\n\n"
      "| set | rig | truths | %s | %s | %s | %s | %s / oracle | %s / oracle | %s / oracle |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      opt.scenes, opt.seed, opt.seed + unsigned(opt.scenes) - 1, kRowNames[kSgm], second.c_str(),
      kRowNames[kTruth], kRowNames[kOracle], kRowNames[kSgm], second.c_str(), kRowNames[kTruth]);
  std::string last;
  SetResult all;
  auto flush = [&] {
    if (!last.empty() && opt.sizes.size() * opt.baselines.size() > 1)
      print_row(("**" + last + "**").c_str(), "all", all);
    all = SetResult();
  };
  for (const SetResult& r : results) {
    if (r.kind != last) flush();
    last = r.kind;
    char rig[64];
    std::snprintf(rig, sizeof rig, "%dx%d, B %.2f, %d disp", r.width, r.width * 3 / 4, r.baseline,
                  r.num_disparities);
    print_row(r.kind.c_str(), rig, r);
    for (int k = 0; k < kRows; ++k) all.rows[std::size_t(k)].add(r.rows[std::size_t(k)]);
  }
  flush();
  std::printf(
      "\nGround-truth disparity against the oracle: obstacles the oracle finds and the "
      "pipeline misses, by cause; its boxes matching no obstacle; obstacles it finds and the "
      "oracle misses.\n\n"
      "| set | rig | merged | touching | split | partial | ground | small | mask | false boxes "
      "| oracle misses |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const SetResult& r : results) {
    std::printf("| %s | %dx%d, B %.2f |", r.kind.c_str(), r.width, r.width * 3 / 4, r.baseline);
    for (int c : r.causes) std::printf(" %d |", c);
    std::printf(" %d | %d |\n", r.false_boxes, r.oracle_misses);
  }
  if (opt.diagnose > 0) {
    std::printf("\nDiagnosed (ground-truth disparity through the pipeline):\n\n");
    for (const SetResult& r : results)
      for (const std::string& n : r.notes)
        std::printf("* %s %dx%d B %.2f, %s\n", r.kind.c_str(), r.width, r.width * 3 / 4, r.baseline,
                    n.c_str());
  }
  return 0;
}
