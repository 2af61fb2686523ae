// Stage aggregate of the SGM fallback: one half of the paths over the whole image, and where
// the two halves meet per row.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <opencv2/core.hpp>
#include <vector>

#include "uav/sgm_disparity.hpp"

namespace uav::fallback::sgm {

using u16 = std::uint16_t;

/// Where the two halves meet. The half that starts a row first claims the row's slot in the
/// shared volume and writes its sums there; the other writes into its own row buffer and, at
/// the row's end, runs select on both (waiting for the claimer if it is still on the row,
/// which happens only where the halves pass each other). One volume, each sum written once;
/// results do not depend on which half comes first.
struct RowMeeting {
  std::vector<u16>* parked;  ///< H x W x Dp
  std::size_t row_lanes;
  std::mutex lock;
  std::condition_variable finished;
  std::vector<char> claimed, done;
  std::function<void(int y, const u16* mine, u16* parked_row)> select;
  RowMeeting(std::vector<u16>* volume, int h, std::size_t lanes,
             std::function<void(int, const u16*, u16*)> on_second)
      : parked(volume),
        row_lanes(lanes),
        claimed(std::size_t(h), 0),
        done(std::size_t(h), 0),
        select(std::move(on_second)) {}
  /// Where this half writes row y: the volume's slot when it is the first to start the row,
  /// else `own`.
  u16* start(int y, u16* own) {
    std::lock_guard<std::mutex> guard(lock);
    if (claimed[std::size_t(y)]) return own;
    claimed[std::size_t(y)] = 1;
    return slot(y);
  }
  void finish(int y, const u16* row) {
    if (row == slot(y)) {
      {
        std::lock_guard<std::mutex> guard(lock);
        done[std::size_t(y)] = 1;
      }
      finished.notify_all();
      return;
    }
    {
      std::unique_lock<std::mutex> guard(lock);
      finished.wait(guard, [&] { return done[std::size_t(y)] != 0; });
    }
    select(y, row, slot(y));
  }
  u16* slot(int y) { return parked->data() + std::size_t(y) * row_lanes; }
};

/// Stage aggregate, one half of the paths. forward: rows top-down, pixels left to right,
/// paths (1,0), (0,1) [, (1,1), (-1,1)]; backward: rows bottom-up, right to left, paths
/// (-1,0), (0,-1) [, (-1,-1), (1,-1)], from the census distances `costs` (bytes, W x Dp per
/// row). Hands each row's sum of its paths' L (W x Dp, 16-bit) to `meeting`. Runs on 8-bit
/// lanes where every L fits a byte (P1 + P2 + 64 <= 255), else on 16-bit ones: the same L.
void aggregate_half(const cv::Mat& left, const std::uint8_t* costs, const SgmParams& p,
                    bool forward, RowMeeting& meeting);

}  // namespace uav::fallback::sgm
