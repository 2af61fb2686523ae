// uav::GlobalMap - a world-frame 2.5-D grid fusing each frame's 3-D points with the vehicle pose.
//
// Frames and units. The *world* frame is the trajectory's (metres). `up` (any unit vector,
// default +z as in ENU/EuRoC) splits it into a horizontal plane and a height:
//   e1 = the world x axis projected on the plane (world y when x is parallel to up), e2 = up x e1,
//   plane coordinates (a, b) = (p . e1, p . e2), height above ground h = p . up - ground_height_m.
// For up = +z, (a, b) are world (x, y). Cells are squares of `cell_m` in (a, b); global cell
// index (i, j) = (floor(a / cell_m), floor(b / cell_m)), returned as cv::Point(i, j).
//
// Per cell: a height histogram of the points that fell in it (`hist_bins` bins over
// [hist_min_m, hist_max_m) above ground; heights outside go to the end bins), the log-odds L
// that the *flight band* [flight_band_min_m, flight_band_max_m] above the cell holds an
// obstacle, and the stamp of its last update. A cell is known once a point fell in it or a ray
// crossed it; occupied when L > occupied_threshold. Because L only counts evidence inside the
// flight band, occupied == "obstacle the planner must avoid": the ground, a canopy or a ceiling
// above the band raise the histogram, never L.
//
// Sensor model (stereo; off when disparity_sigma_px = 0, then every point is exact). A point's
// depth z is its camera-frame z; its disparity d = f B / z carries the matcher's noise
// sigma_d (pixels), so by first-order propagation its depth is uncertain by
//   sigma_z = z^2 sigma_d / (f B)        (f B = focal_baseline_px_m, pixel metres).
// Points with sigma_z > max_sigma_m are not hits and add nothing to the histograms; their rays
// clear space up to the depth z_max = sqrt(max_sigma_m f B / sigma_d) where sigma_z reaches the
// bound. Every other point keeps its weight in the cell of its measured position and its depth
// uncertainty spreads the evidence along its ray, by the three-point Gauss-Hermite rule for a
// Gaussian depth (exact for the moments up to the fifth): weight 2/3 at the measured depth z and
// 1/6 at each of z -+ sqrt(3) sigma. The spread is of what the points of one cell and frame say
// together, not of each point alone: the n band points measured in a cell are one estimate of the
// surface there, their mean, uncertain along the mean ray by sqrt(sum sigma_z^2) / n (a single
// point: its own sigma_z). Its two nodes get n / 6 each, in the cells they fall in. Spreading each
// point alone would convolve the face with the noise twice (its measured points already scatter
// by the matcher's real noise): every dense face, hundreds of points a frame, gave 1/6 of them to
// the cell before it and, seen obliquely at a gap's edge, to the cell beside it in the gap, far
// above the hit rule (gap courses went round the row; bench/README.md, issue 16). Now a patch of n
// points reaches sqrt(3) sigma_z / sqrt(n) past its mean: a sparse one (far, few points) is spread
// over the cells it may lie in, a dense one stays where it was measured. Each point's
// height-histogram count goes to the cell of its measured position; its ray ends at its own near
// node, z - sqrt(3) sigma_z, so free space is carved only up to the cell before the first cell the
// point may lie in.
//
// Evidence per frame (each cell updated at most once per frame, hits first, as OctoMap does):
//  * hit: the cell received a hit weight >= min_hit_points (points; under the sensor model its
//    measured points give it 2/3 of their count and the nodes of cell means 1/6 of theirs) with
//    heights inside the band, and (when point_spacing_rad > 0 and
//    min_hit_area_m2 > 0) that weight stands for >= min_hit_area_m2 of surface:
//    L <- min(clamp_max, L + log_odds_hit).
//    The area rule makes the evidence a cell needs independent of the image resolution. A
//    point seen at depth z stands for the patch (z point_spacing_rad)^2 facing the camera (its
//    pixel footprint), so a face gives a cell the same area at any f and depth, while the number
//    of points it gives grows with (f / z)^2. With a fixed count, the few points that disparity
//    noise scatters beside or behind a face pass the rule where the points are dense (large
//    images, near faces) and the cells around every face turn occupied or not with the noise
//    (compressed frames gave 20 % more cells than lossless ones at 640x480; see bench/README.md);
//    a node at depth k z counts (k z point_spacing_rad)^2 times its weight;
//  * trust (trust_taper > 0; stereo_map_params: 0.3): the points' weight in the hit rule above
//    (min_hit_points) is their trust, 1 - (sigma_z / max_sigma_m) = 1 - (z / z_max)^2 over the
//    taper, clamped to [0, 1]: full up to sigma_z = (1 - taper) max_sigma_m (0.84 z_max at 0.3),
//    falling to 0 at z_max. A point just inside the depth the model trusts is a hair from being
//    dropped, and a few of them (a far mismatch, or the near tail of a face just beyond z_max,
//    cut by the limit) are not a surface; a face there still gives a cell hundreds of points.
//    The nodes of a cell mean carry its points' mean trust. On the demo's flight the MJPEG map's
//    one phantom and a cell 0.35 m before a face were each made by 3-6 points at 0.97-1.0 z_max
//    in the flight's last frames (bench/README.md, issue 16, sessions 13-14). The other rules
//    below weigh the points untrusted;
//  * tails (min_neighbour_share > 0; stereo_map_params: 0.2): a cell whose band hit weight is
//    below that share of the densest of its 8 neighbours' in the same frame is not a hit. A
//    face's measured points scatter by the matcher's noise; the few that land in the cells before,
//    behind or beside it (2-10 % of a face's hundreds: still far above min_hit_points) are the
//    noise's tail, not a surface. Two cells that share a face get comparable weights and both
//    stay; an isolated obstacle (a post) is its own densest neighbour. A cell already occupied
//    stays a hit down to half the share (tail_hysteresis 0.5; without it, cells at the share
//    flickered, and the EuRoC standing clip's map grew by 2 of 30 cells). What it costs: a face
//    that enters a cell by less than the share of its neighbour's width (6 cm of a 0.3 m cell)
//    leaves that cell free, within the planner's margin. Such face-edge cells get hundreds of
//    points a frame, 10-50 % of their neighbour's, and so do the cells beside a face that the
//    matcher's edge fattening fills (points at the face's depth, 0.05-0.35 m into a gap): the share
//    decides them frame by frame, so which of them end occupied follows the noise of the last
//    frames (a codec, a 2 cm change of the flown path; bench/README.md, issue 16, session 15). With
//    tail_holds (off by default) a refused cell keeps its log-odds instead of taking the miss of
//    the rays that crossed it: 1 when every other hit rule accepts it, 2 whenever it is a tail.
//    With tail_memory > 0 the share is not one frame's but the cell's running share (an
//    exponential mean over the frames that gave it band points), so that one noisy frame moves
//    such a cell's verdict by a part of its share only.
//    On the 32 seen 320x240 flights of session 16 neither tail_holds, tail_memory nor
//    tail_hysteresis cut the cells where PNG and MJPEG maps differ (51 with the defaults, 47-63
//    with one of them on); tail_holds 1 brought the seen 640x480 flights closer (100-103: 4 of 4
//    within 10 %, against 3; the demo's +5.9 % against +12.5 %; bench/README.md, issue 16,
//    session 16);
//  * miss: otherwise, when a ray from the camera to a point crossed the cell inside the band.
//    Rays are cast once per (end cell, run of consecutive height bins) with a 2-D
//    Amanatides-Woo traversal in the plane; the heights the rays had over each crossed cell are
//    kept as a bin mask. The miss applies when those heights meet the cell's supported band bins
//    (>= min_support_points points), or the cell has none: L <- max(clamp_min, L +
//    log_odds_miss), and the cell's band bins are halved (its band evidence decays with L).
//    A ray passing above a low box therefore does not erase it, while free space seen through
//    an obstacle's heights makes it fade (moving things, noise). Crossings shorter than
//    min_crossing_cells of a cell (grazed corners) are ignored.
//  * a cell mean's nodes say where its surface may lie, not where it was measured. A hit can
//    also be made to need (min_measured_share > 0) that share of the cell's band hit weight to
//    come from points measured in the cell (their 2/3; exact points: all of it), so that nodes
//    alone never make one (off by default: with the spread of cell means the nodes rarely reach
//    the hit rule alone, and the share made standing-still maps flicker).
//  * passes (max_pass_ratio > 0; stereo_map_params: 6): a surface stops the rays that meet it.
//    A cell whose band points' heights were crossed, in the same frame, by more than
//    max_pass_ratio rays per point of its band hit weight that went on to end beyond it is not a
//    hit. A ray counts where its fan's line crosses the cell by half a cell or more, in the share
//    of the fan's heights there that the cell's points hold. Phantoms at 640x480 are mostly
//    mismatched ground and sky pixels, and compressed box pixels, matched too near: blobs of one
//    wrong disparity (their points' image neighbours lie at the same depth: the flying-pixel
//    test and the speckle filter have removed the isolated ones) floating in free space that the
//    rays to the ground and wall behind them pass through. The fans are one line per end cell,
//    so rays that went beside a true face within its cell count against it too: at ratios 1-3
//    true cells were lost with the phantoms; at 6 the phantoms of 640x480 flights fall from a
//    third of the map to a tenth, 7 % of its true cells go, and gap courses that a phantom sent
//    round the row fly through the gap (bench/README.md, issue 16, session 12).
//  * points farther than max_range_m are not hits; their rays clear space up to max_range_m.
//  * points lower than min_point_height_m (under the ground's surface: mismatches, mostly of
//    weak ground texture) are neither hits nor histogram counts; their rays clear.
// Explaining a cell: watch_cell() makes every integrate() fill last_account() for one cell: its
// points (depth, sigma, trust and which rule dropped them), the cell means' nodes that fell in it,
// its band weights, which hit rules refused it, the rays' heights over it and its support, whether
// the miss was applied, and L before and after the frame (describe() writes it as text;
// uav_eval_map_codecs' UAV_EVAL_MAP_EXPLAIN, uav_eval_courses' UAV_EVAL_COURSE_EXPLAIN). The
// point loop is compiled apart for it, so an unwatched map does the same work as before.
//
// The clamps keep L within a few updates of the threshold, so a cell changes its mind after a
// bounded number of contrary frames however long it was seen one way (OctoMap's clamping).
//
// Ground. Heights are measured from ground_height_m, which set_ground_height() may move during
// a flight (a ground estimate smoothed over frames, GroundHeightFilter): later points and all
// queries use the new height; the histogram counts already stored keep their bins.
//
// Bounded extent: the map keeps a square window of `window_m` around the vehicle (recentred on
// the camera at every integrate()); cells leaving it are forgotten. Storage is a fixed ring
// buffer allocated once, so memory_bytes() is constant however long the flight.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// Everything a GlobalMap can be told. Lengths and heights in metres, log-odds in nats.
struct GlobalMapParams {
  double cell_m = 0.3;             ///< cell edge in the horizontal plane
  double window_m = 40.0;          ///< edge of the square window kept around the vehicle
  cv::Vec3d up{0, 0, 1};           ///< world "up" (normalised; need not be an axis)
  double ground_height_m = 0.0;    ///< world height (p . up) of the ground
  double hist_min_m = -0.6;        ///< histogram range above ground: [hist_min_m, hist_max_m)
  double hist_max_m = 6.6;         ///< (heights outside are counted in the end bins)
  int hist_bins = 24;              ///< 1 .. 32 bins
  double flight_band_min_m = 0.3;  ///< heights above ground that count as obstacles
  double flight_band_max_m = 3.0;
  double log_odds_hit = 0.85;   ///< > 0
  double log_odds_miss = -0.4;  ///< < 0
  double clamp_min = -2.0;      ///< L stays in [clamp_min, clamp_max]
  double clamp_max = 3.5;
  double occupied_threshold = 0.5;  ///< occupied when L > this (log-odds)
  double max_range_m = 15.0;        ///< points farther from the camera are not hits
  /// Points lower than this above the ground (i.e. under its surface, where the ground would
  /// hide them) are mismatches: their rays clear, they add no counts (< flight_band_min_m).
  double min_point_height_m = -0.3;
  int min_hit_points = 2;  ///< band points a cell needs in one frame for a hit
  /// Angle between neighbouring points of a frame, radians (the detector's point step / f); 0 =
  /// no area rule (a cell's hit needs only min_hit_points).
  double point_spacing_rad = 0;
  /// Surface a cell's band points must stand for in one frame for a hit, m^2 (with a
  /// point_spacing_rad; see the file comment). 0 = off: 0.002 brought JPEG and PNG maps closer
  /// at 640x480 but cost a gap course at 320x240 (bench/README.md, issue 16).
  double min_hit_area_m2 = 0;
  /// Share of a cell's band hit weight that points measured in the cell must give for a hit, in
  /// [0, 1] (the rest: the nodes of cell means measured elsewhere; see the file comment).
  /// 0 = off: 0.5 flew all ten gap courses 101-110 but made the standing-still map flicker by
  /// 6-8 % and halved the small flights' maps (bench/README.md, issue 16).
  double min_measured_share = 0;
  /// Share of the band hit weight of the densest of its 8 neighbours (same frame) that a cell's
  /// own must reach for a hit, in [0, 1) (see the file comment; 0 = off).
  double min_neighbour_share = 0;
  /// 1: a cell that every hit rule but the tail rule accepts keeps its log-odds instead of
  /// taking the miss of the rays that crossed it (see the file comment); 2: every cell the tail
  /// rule refuses; 0 = off.
  int tail_holds = 0;
  /// Memory of the tail rule's share, in [0, 1): the share a cell is judged on is its running
  /// share, memory x its previous one + (1 - memory) x this frame's (updated on the frames that
  /// give it band points); 0 = this frame's share alone (see the file comment).
  double tail_memory = 0;
  /// The share an occupied cell must keep to stay a hit, as a part of min_neighbour_share, in
  /// (0, 1] (hysteresis; 1 = none; see the file comment).
  double tail_hysteresis = 0.5;
  /// Rays that crossed a cell at the heights of its band points and went on (same frame), per
  /// point of its band hit weight, above which the cell is not a hit (see the file comment;
  /// >= 0, 0 = off; stereo_map_params: 6).
  double max_pass_ratio = 0;
  /// Under the sensor model: the share of max_sigma_m over which a band point's trust falls from
  /// 1 (sigma_z <= (1 - trust_taper) max_sigma_m) to 0 (sigma_z = max_sigma_m), in [0, 1]; the
  /// hit rule counts trusted points (see the file comment). 0 = off (every point trusted);
  /// stereo_map_params: 0.3.
  double trust_taper = 0;
  int min_support_points = 3;       ///< a bin is supported with this many points ...
  double support_fraction = 0.2;    ///< ... and (robust height) this fraction of the fullest bin
  double min_crossing_cells = 0.2;  ///< shorter ray crossings (in cells) do not clear
  /// Sensor model (see the file comment): the matcher's disparity noise, pixels (>= 0; 0 = the
  /// points are exact and the model is off).
  double disparity_sigma_px = 0;
  double focal_baseline_px_m = 0;  ///< f B of the rig, pixel metres (> 0 when sigma_d > 0)
  /// Points whose depth sigma exceeds this are not hits, metres (> 0); NaN = half a cell.
  double max_sigma_m = std::numeric_limits<double>::quiet_NaN();
};

/// Parameters of a map fed by a stereo matcher: the sensor model with the matcher's sigma_d
/// (pixels) and the rig's f B (pixel metres), 3 band points per cell and frame for a hit (on the
/// EuRoC standing clip, 2 let single-frame clusters of mismatches flicker in and out), the tail
/// rule at min_neighbour_share 0.2 (gap courses 121-130: 10 of 10 at 320x240 and 640x480, against
/// 9 and 7 without it; bench/README.md, issue 16), and the points' angular spacing (radians: the
/// detector's point step / f) for the area rule (off while min_hit_area_m2 = 0), and the pass
/// rule at max_pass_ratio 6 (phantoms of 640x480 flights 76-79: 34 % of the map -> 10 %;
/// gap courses 151-160 at 640x480: 10 of 10 against 8), and the trust taper 0.3 (MJPEG vs PNG
/// within 10 % on 7 of 13 320x240 flights 76-88 against 3; the demo's flight +12.5 % against +25).
GlobalMapParams stereo_map_params(double disparity_sigma_px, double focal_baseline_px_m,
                                  double point_spacing_rad);

/// World-frame 2.5-D occupancy and height map with a rolling window (see the file comment for
/// the frames, the update rule and the bounds). Single-threaded object.
class GlobalMap {
 public:
  /// Validates `params` (cell > 0, window >= 2 cells, |up| > 0, 1 <= bins <= 32, band inside a
  /// sensible order, hit > 0 > miss, clamps ordered, max range > 0, ...) and allocates the
  /// window. Throws Error{InvalidArgument} naming the parameter. The window starts centred on
  /// the world origin.
  explicit GlobalMap(const GlobalMapParams& params = {});

  /// Fuses one frame. `points_camera`: 3-D points in the camera frame (metres; non-finite
  /// points and points at the camera centre are skipped); `camera_to_world` maps them into the
  /// world frame; `stamp_s` is stored as the update time of every touched cell. Recentres the
  /// window on the camera first. Throws Error{InvalidArgument} when the pose or stamp is not
  /// finite.
  void integrate(const std::vector<cv::Vec3f>& points_camera,
                 const Eigen::Isometry3d& camera_to_world, double stamp_s);

  /// Footprint clearing: the space the vehicle occupies is free. The cell under `vehicle_world`
  /// and every window cell whose centre lies within `radius_m` of it (horizontally) become
  /// known free: L = clamp_min, their flight-band histogram bins emptied, stamp `stamp_s`.
  /// Clears what stereo mismatches put on the vehicle (points nearer than any real obstacle
  /// can be: it would already have hit it). Throws Error{InvalidArgument} for a non-finite
  /// point or stamp or a negative radius.
  void clear_footprint(const cv::Vec3d& vehicle_world, double radius_m, double stamp_s);

  /// Sets the ground's world height (p . up) for the frames to come and every query (see the
  /// file comment). Throws Error{InvalidArgument} when not finite.
  void set_ground_height(double world_height_m);
  /// The disparity sigma of the frames to come, pixels (the sensor model's sigma_d, e.g. as
  /// measured on each frame: StereoObstacleDetector::frame_disparity_sigma_px); moves
  /// depth_sigma() and max_sigma_depth(). Throws Error{InvalidArgument} for px <= 0 or not
  /// finite, or when the map was made without the sensor model (disparity_sigma_px = 0).
  void set_disparity_sigma(double px);
  /// Depth sigma of a point at camera-frame depth z, metres (0 without the sensor model).
  double depth_sigma(double z) const { return z * z * sigma_per_z2_; }
  /// Depth beyond which points are not hits under the sensor model (+inf without it), metres.
  double max_sigma_depth() const { return max_sigma_depth_; }

  /// Moves the window so that its centre cell holds `world` (cells leaving it are dropped).
  void recenter(const cv::Vec3d& world);
  /// Forgets every cell (window position kept).
  void clear();

  const GlobalMapParams& params() const { return params_; }

  // --- frames -------------------------------------------------------------------------------
  /// Horizontal plane axes e1, e2 and the unit up vector, in world coordinates.
  cv::Vec3d axis_e1() const { return e1_; }
  cv::Vec3d axis_e2() const { return e2_; }
  cv::Vec3d axis_up() const { return up_; }
  /// Plane coordinates (a, b) of a world point, metres.
  cv::Vec2d to_plane(const cv::Vec3d& world) const;
  /// Height of a world point above the ground, metres.
  double height_above_ground(const cv::Vec3d& world) const;
  /// World point with plane coordinates `plane` and `height_above_ground_m`.
  cv::Vec3d to_world(const cv::Vec2d& plane, double height_above_ground_m) const;
  /// Global index of the cell holding plane point `plane`.
  cv::Point cell_of(const cv::Vec2d& plane) const;
  /// Global index of the cell under a world point.
  cv::Point cell_of_world(const cv::Vec3d& world) const { return cell_of(to_plane(world)); }
  /// Plane coordinates of a cell's centre.
  cv::Vec2d cell_center(cv::Point cell) const;

  // --- window -------------------------------------------------------------------------------
  /// Cells along each side of the window (round(window_m / cell_m), at least 2).
  int window_cells() const { return n_; }
  /// Global index of the window's first cell: window column c, row r is global cell
  /// (origin.x + c, origin.y + r). All window views below use this layout: row index grows
  /// along e2, column index along e1 (so an image of them shows e2 pointing down).
  cv::Point window_origin() const { return {i0_, j0_}; }
  bool in_window(cv::Point cell) const;

  // --- per cell (global index; cells outside the window are unknown) ------------------------
  bool known(cv::Point cell) const;
  /// Log-odds of an obstacle in the flight band (0 = unknown).
  double log_odds(cv::Point cell) const;
  /// 1 / (1 + exp(-L)); 0.5 for unknown cells.
  double occupancy_probability(cv::Point cell) const;
  /// L > occupied_threshold: an obstacle inside the flight band.
  bool occupied(cv::Point cell) const;
  /// Top of the highest histogram bin holding >= max(min_support_points, support_fraction x
  /// the fullest bin's count) points, metres above ground; NaN when no bin qualifies.
  double robust_height(cv::Point cell) const;
  /// Bottom of the lowest and top of the highest such bin, metres above ground (NaN, NaN when
  /// none).
  cv::Vec2d height_span(cv::Point cell) const;
  /// Histogram counts of a cell (hist_bins values; zeros when outside the window). Counts are
  /// weights: halved when the cell is seen through, and all halved when one reaches 4096.
  std::vector<int> histogram(cv::Point cell) const;
  /// Stamp of the cell's last update, seconds; NaN when unknown.
  double last_update(cv::Point cell) const;

  // --- window views (n x n, layout of window_origin()) --------------------------------------
  /// CV_32FC1 occupancy probability, 0.5 where unknown.
  cv::Mat occupancy_grid() const;
  /// CV_8UC1 255 where occupied, else 0.
  cv::Mat occupied_mask() const;
  /// CV_8UC1 255 where known, else 0.
  cv::Mat known_mask() const;
  /// CV_32FC1 robust height above ground, NaN where none.
  cv::Mat height_grid() const;

  int occupied_cells() const;
  int known_cells() const;
  /// Bytes held by the map (its fixed buffers and per-frame scratch), constant after
  /// construction.
  std::size_t memory_bytes() const;

  // --- explaining one cell (a debugging hook; off unless watch_cell() was called) -----------
  /// What became of one point measured in the watched cell (its measured position there).
  enum class PointFate {
    Band,         ///< inside the flight band: part of the cell's hit weight
    OffBand,      ///< outside the band (ground or above it): histogram count only
    BelowGround,  ///< lower than min_point_height_m: no hit, no count, its ray clears
    BeyondSigma,  ///< deeper than max_sigma_depth(): its ray clears up to z_max
    BeyondRange,  ///< farther than max_range_m: its ray clears up to it
    OutOfWindow   ///< its spread reaches outside the window: its ray clears up to the edge
  };
  struct WatchedPoint {
    double z = 0, sigma_z = 0, trust = 1, height = 0;  // depth, its sigma, trust, height
    PointFate fate = PointFate::Band;
  };
  /// A node of a cell mean (measured in cell `from`) that fell in the watched cell.
  struct WatchedNode {
    cv::Point from;    // global cell the mean's points were measured in
    int points = 0;    // points of the mean: the node's weight in sixths
    double z = 0;      // the mean's depth, metres
    double scale = 1;  // the node's scale along the mean ray (1 -+ rel)
    double trust_sixths = 0;
  };
  /// One frame's account of the watched cell: its points and nodes, the rules' verdict on its
  /// bucket, the rays that crossed it, and its log-odds before and after the frame.
  struct CellAccount {
    cv::Point cell;
    bool in_window = false;
    std::vector<WatchedPoint> points;
    std::vector<WatchedNode> nodes;
    double band_weight = 0;        // band hit weight, points (band_sixths / 6)
    double trusted_weight = 0;     // ... times trust: what min_hit_points is compared with
    double measured_weight = 0;    // ... of the points measured in the cell
    double densest_neighbour = 0;  // the densest of the 8 neighbours' band weight, points
    bool tail = false;             // below min_neighbour_share of it
    int passes = 0;                // rays that crossed the points' heights and went on
    double band_area_m2 = 0;       // the area rule's surface
    bool hit = false;
    std::string refused;  // the rules that refused the hit: "weight tail pass area measured"
    std::uint32_t crossed_bins = 0, supported_bins = 0;  // rays' heights over it; its support
    bool miss = false;                                   // the miss was applied
    bool miss_kept = false;  // crossed, but not at its supported heights: no miss
    double log_odds_before = 0, log_odds_after = 0;
    bool clamped = false;  // the update stopped at clamp_min or clamp_max
  };
  /// Watches `cell` (global index): every later integrate() fills last_account() for it.
  void watch_cell(cv::Point cell);
  /// Stops watching (integrate() then does no bookkeeping for it).
  void unwatch_cell() { watching_ = false; }
  bool watching() const { return watching_; }
  /// The account of the watched cell in the last integrate() (empty before one).
  const CellAccount& last_account() const { return account_; }
  /// One line per rule and per point (at most `max_points` points listed, the rest summed).
  static std::string describe(const CellAccount& a, int max_points = 12);

  // --- exports ------------------------------------------------------------------------------
  /// Drawing options of to_png.
  struct PngOptions {
    int pixels_per_cell = 4;             ///< 1 .. 32
    std::vector<cv::Vec3d> track_world;  ///< vehicle track (world points), drawn blue
    std::vector<cv::Vec3d> path_world;   ///< planned path (world points), drawn green
    double scale_bar_m = 5.0;            ///< length of the scale bar (0 = none)
  };
  /// Top-down picture of the window, BGR, e2 pointing up and e1 right: unknown cells dark
  /// grey, known free cells grey shaded by robust height, occupied cells coloured by height
  /// (blue at the ground .. red at the top of the flight band and above) with brightness from
  /// the occupancy probability; vehicle track, planned path (with its waypoints), a scale bar
  /// and a legend drawn on top.
  cv::Mat to_png(const PngOptions& options) const;
  /// Writes the top of every cell with a robust height as a point (world frame, cell centre at
  /// the top height), coloured by height, as binary little-endian PLY (x y z float, red green
  /// blue uchar). Written atomically; throws Error{Io}.
  void write_ply(const std::string& path) const;
  /// Writes an OctoMap binary tree (.bt, resolution cell_m, world frame) holding, for every cell
  /// with a robust height span, voxels from the span's bottom to its top; the flight-band part
  /// of a cell only when it is occupied (faded obstacles leave no voxels). Written atomically;
  /// throws Error{Io}.
  void write_octomap_bt(const std::string& path) const;
  /// Centres of the voxels write_octomap_bt writes (world frame), cell by cell in window order.
  std::vector<cv::Vec3d> occupied_voxels() const;

 private:
  /// Points of one frame that ended in one cell.
  struct Bucket {
    int col = 0, row = 0;         // window cell
    int band_sixths = 0;          // hit weight inside the flight band, sixths of a point
    double band_area = 0;         // hit weight x (z point_spacing_rad)^2, sixths of a m^2
    int measured_sixths = 0;      // band hit weight of the points measured in the cell, sixths
    double trust_sixths = 0;      // band hit weight x each point's trust, sixths of a point
    int rays = 0;                 // ray ends (nearer spread points, or clipped ends) in the cell
    int points = 0;               // points added to the histogram
    double sum_u = 0, sum_v = 0;  // sum of ray ends, window cell units
    std::uint32_t bins = 0;       // height bins of the ray ends
    // Band points measured in the cell under the sensor model: count, sums of their offsets
    // from the camera (window cell units; height metres), depth z, z^4 and pixel footprint.
    int spread_n = 0;
    double spread_du = 0, spread_dv = 0, spread_dh = 0, spread_z = 0, spread_z4 = 0;
    double spread_area = 0, spread_trust = 0;
    bool tail = false;             // weaker than min_neighbour_share of a neighbour's band weight
    std::uint32_t point_bins = 0;  // height bins of the band points measured in the cell
    int passes = 0;                // rays that crossed the cell at those heights, went on
  };
  std::size_t slot(cv::Point cell) const;
  /// Ring slot of window cell (col, row).
  std::size_t window_slot(int col, int row) const {
    const int c = ring_c_ + col, r = ring_r_ + row;
    return static_cast<std::size_t>(r >= n_ ? r - n_ : r) * n_ + (c >= n_ ? c - n_ : c);
  }
  void clear_slot(std::size_t s);
  void recenter_plane(double a, double b);
  std::uint32_t supported_bins(std::size_t s, std::uint32_t mask) const;
  /// The bucket of window cell (col, row) at ring slot `slot`, made empty on first use.
  Bucket& bucket_at(std::size_t slot, int col, int row);
  bool is_hit(const Bucket& b) const { return !b.tail && hit_but_tail(b); }
  /// The tail rule refused b and tail_holds keeps its log-odds.
  bool holds(const Bucket& b) const {
    return b.tail && (params_.tail_holds == 2 || (params_.tail_holds == 1 && hit_but_tail(b)));
  }
  /// Every hit rule but the tail rule holds.
  bool hit_but_tail(const Bucket& b) const {
    return b.trust_sixths >= 6 * params_.min_hit_points && b.band_area >= min_area_sixths_ &&
           b.measured_sixths >= params_.min_measured_share * b.band_sixths &&
           !(params_.max_pass_ratio > 0 && 6.0 * b.passes > params_.max_pass_ratio * b.band_sixths);
  }
  /// Gives the nodes of each bucket's mean spread point their weight (see the file comment).
  void spread_buckets(double cam_u, double cam_v, double cam_h);
  /// Marks the buckets whose band weight is below min_neighbour_share of a neighbour's.
  void mark_tails();
  /// The largest band weight (sixths) of the buckets of bk's 8 neighbours this frame.
  int densest_neighbour(const Bucket& bk) const;
  /// A point measured in the watched cell (height above ground, trust; fills account_.points).
  void note_point(bool beyond_range, bool is_point, double z, double height, double trust);
  /// The watched bucket's verdict, crossing and log-odds (before apply_evidence).
  void note_verdict(std::size_t watched_slot);
  /// Which rules refuse bk's hit (the words of CellAccount::refused).
  std::string refusals(const Bucket& bk) const;
  void cast(const Bucket& bucket, double cam_u, double cam_v, double cam_h);
  void apply_evidence(double stamp_s);
  double bin_bottom(int bin) const { return params_.hist_min_m + bin * bin_m_; }
  /// Histogram bin of a height, clamped to the end bins without a branch (heights are finite).
  /// Held by value, so that a hot loop copies it into registers instead of reading the
  /// parameters again after every store.
  struct HeightBins {
    double min_m = 0, inv_bin_m = 0, top = 0;  // top: the last bin's index
    int of(double h) const {
      const double x = (h - min_m) * inv_bin_m;
      return static_cast<int>(std::min(std::max(x, 0.0), top));
    }
  };

  GlobalMapParams params_;
  cv::Vec3d up_, e1_, e2_;
  int n_ = 0;
  int i0_ = 0, j0_ = 0;
  int ring_c_ = 0, ring_r_ = 0;  // ring slot column / row of window cell (0, 0)
  double bin_m_ = 0;
  HeightBins bins_;
  std::uint32_t band_bins_ = 0;  // bins overlapping the flight band
  double sigma_per_z2_ = 0;      // sigma_d / (f B), 1 / metres
  double max_sigma_m_ = 0;       // resolved max_sigma_m
  double max_sigma_depth_ = std::numeric_limits<double>::infinity();
  double area_per_z2_ = 0;      // point_spacing_rad^2
  double min_area_sixths_ = 0;  // 6 min_hit_area_m2 with the area rule, else 0

  std::vector<std::uint16_t> hist_;  // n*n*bins
  std::vector<float> log_odds_;      // n*n
  std::vector<double> stamp_;        // n*n, NaN = unknown
  std::vector<float> share_;         // n*n, the tail rule's running share; NaN = none yet

  // per-frame scratch, sized once
  std::vector<std::int32_t> bucket_of_;  // n*n, -1 = none
  std::vector<std::uint32_t> cleared_;   // n*n, bins seen through this frame
  std::vector<Bucket> buckets_;
  std::vector<std::int32_t> cleared_list_;  // n*n; the slots cleared this frame: the first
  std::size_t cleared_count_ = 0;           // cleared_count_ (each slot at most once)
  // the watched cell (watch_cell)
  bool watching_ = false;
  cv::Point watched_;
  CellAccount account_;
};

}  // namespace uav
